"""Notebook-style: a backward minimax path and a capture region, with matplotlib.

    python examples/plot_paths.py [--out DIR]

Writes ``run3_path.png`` (thesis Run 3, 10 s backward, standard model: both aircraft's
paths, and H = 1 + H_P + H_E, zero along a minimax path by Eq. 4-57) and
``capture_region.png`` (the vectogram game of kind at F_P / F_E = 0.9 and rho = 12,000 ft:
the class of each start by the valid roots of Eq. 6-95, and the Value).
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import dogfight  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--out", default=".")
out = pathlib.Path(ap.parse_args().out)
out.mkdir(parents=True, exist_ok=True)

# %% A backward path: thesis Run 3 (Appendix C), 10 s before capture.
path = dogfight.backward(dogfight.THESIS_RUNS[2], 10.0, sample_dt=0.05)
fig = plt.figure(figsize=(11, 4.5))
ax = fig.add_subplot(1, 2, 1, projection="3d")
for rows, name, color in ((path.pursuer, "pursuer", "tab:blue"), (path.evader, "evader", "tab:red")):
    ax.plot(rows[:, 0], rows[:, 1], rows[:, 2], color=color, label=name)
    ax.scatter(*rows[-1, :3], color=color, marker="o")  # the start (t = -10 s)
ax.set_xlabel("x, ft")
ax.set_ylabel("y, ft")
ax.set_zlabel("z, ft")
ax.set_title(f"Run 3, {path.duration:.0f} s before capture ({path.stop})")
ax.legend()
ax2 = fig.add_subplot(1, 2, 2)
ax2.plot(path.t, path.hamiltonian, label="H = 1 + H_P + H_E")
ax2.plot(path.t, path.h_p - path.h_p[0], label="H_P - H_P(t_f)")
ax2.plot(path.t, path.h_e - path.h_e[0], label="H_E - H_E(t_f)")
ax2.set_xlabel("t - t_f, s")
ax2.set_title("invariants (Appendix A)")
ax2.legend()
fig.tight_layout()
fig.savefig(out / "run3_path.png", dpi=110)

# %% The capture region of the vectogram model at one range.
reg = dogfight.capture_region(ratio=0.9, rho=(12000.0, 12000.0, 1), v_r=(-3000.0, 1000.0, 201),
                              v_t=(0.0, 3000.0, 151))
fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5))
ext = (reg["v_r"][0], reg["v_r"][-1], reg["v_t"][0], reg["v_t"][-1])
im = a1.imshow(reg["class"][0].T, origin="lower", extent=ext, aspect="auto", cmap="tab10", vmin=0, vmax=9)
a1.set_title("class (valid roots of Eq. 6-95): 1 escape, 3 two")
a1.set_xlabel("v_r, ft/s")
a1.set_ylabel("v_t, ft/s")
im2 = a2.imshow(reg["value"][0].T, origin="lower", extent=ext, aspect="auto")
fig.colorbar(im2, ax=a2, label="Value (time to capture), s")
a2.set_title(f"Value at rho = 12,000 ft, D = {reg['d']:.1f} ft/s^2")
a2.set_xlabel("v_r, ft/s")
fig.tight_layout()
fig.savefig(out / "capture_region.png", dpi=110)
print(f"wrote {out / 'run3_path.png'} and {out / 'capture_region.png'}")
print(f"escape share at rho = 12,000 ft: {np.mean(reg['class'] == 1):.3f}")
