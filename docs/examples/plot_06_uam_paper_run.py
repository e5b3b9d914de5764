"""
The paper's UAM run: Figures 6-8
================================

The scenario of the paper's section 4: a helix reference with a 2 m pulse on every
axis for 20 s <= t < 40 s, the task-space PID and FOPID laws, 60 s of the nonlinear
aerial-manipulator model (variant ``"exact"``: the fractional controller in exact
form). :func:`uam.paper.run` simulates both; :mod:`uam.plots` draws the paper's
figures.
"""

from uam import paper, plots

run = paper.run("exact")
print(f"ISE per axis, PID:   {run.pid.metrics().ise}")
print(f"ISE per axis, FOPID: {run.fopid.metrics().ise}")

# %%
# Figure 6: the end-effector trajectory.
fig6 = plots.trajectory_plot({"PID": run.pid, "FOPID": run.fopid})

# %%
# Figure 7: the position errors.
fig7 = plots.error_plot({"PID": run.pid, "FOPID": run.fopid})

# %%
# Figure 8: the linear velocity inputs.
fig8 = plots.velocity_plot({"PID": run.pid, "FOPID": run.fopid})
