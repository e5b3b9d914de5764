"""uam: kinematic model and task-space PID/FOPID control of an aerial manipulator.

The model is the one of Andaluz, Nazate, Leica and Palacios-Navarro, "FOPID-based
trajectory control for an unmanned aerial robotic manipulator": a quadrotor
(planar translation, yaw) carrying a 3-DOF arm, with ``hdot = J(q) U``.
"""

# --- model ------------------------------------------------------------------
# --- end model --------------------------------------------------------------

# --- control and simulation -------------------------------------------------
# --- end control and simulation ---------------------------------------------
