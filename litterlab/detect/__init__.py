"""Detection: a compact torch U-Net per sensor plays the part of the paper's Mask R-CNN, with the
same interface — instances, each with a mask, a class and a score — and temperature scaling
(eq. 3). ``ll.detect`` loads torch; nothing else in litterlab does.
"""

from .detector import Detector, load_detector, save_detector
from .instances import Instance, instances_from_logits, softmax
from .model import UNet

__all__ = ["Detector", "Instance", "UNet", "instances_from_logits", "load_detector", "save_detector", "softmax"]
