# %% [markdown]
# # litterlab demo: watch the next-best-view search
#
# A UUV searches the paper's scene 1 for 11 litter objects with a forward-looking sonar and a
# camera. Each waypoint is chosen by eq. (6): the sum over the voxels it would see of their
# entropy, plus `alpha` for every voxel whose belief lies in `[b_lo, b_hi]`.
#
# - Move **alpha** and the **bounds** and the search reruns (model mode, well under a second).
# - Shorten the **sonar reach** to see how much the search leans on the sonar, and pick the
#   sonar detector's **temperature** `T`.
# - Press **▶ play the search** to replay the current search leg by leg: the map's beliefs
#   rise as the sonar and camera sweep the seafloor, and the planner turns to what is still
#   uncertain. Drag **leg** to step through it by hand.
#
# The demo runs in the paper's world (no natural clutter, clear water) with the shipped sensors
# at the paper's temperature; pick **world: seabed** to put the same search on a cluttered
# seabed in coastal water. The notebooks in this folder rebuild every piece of the method; this
# page only plays with it.

# %%
# %matplotlib widget
import litterlab as ll

explorer = ll.widgets.Explorer("scene1")
explorer.widget
