# %% [markdown]
# # rotordyn quickstart
#
# The paper rotor of Tang et al. (`examples/models/paper_rotor.toml`: 15 Timoshenko elements,
# a 4.8 kg disk, two active magnetic bearings) through the Python bindings: statics, the modes
# at 838 rad/s, a Campbell diagram and the unbalance response. Run it as a script
# (`python python/examples/quickstart.py`) or cell by cell (`# %%`) in Jupyter or VS Code.
# SI units throughout: m, kg, N, rad/s, s.

# %%
import pathlib

import numpy as np

import rotordyn

# The repository: above this file, or above the notebook's working folder.
here = pathlib.Path(__file__).resolve().parent if "__file__" in globals() else pathlib.Path.cwd()
ROOT = next(p for p in [here, *here.parents] if (p / "examples" / "models").is_dir())
model = rotordyn.Model.from_file(ROOT / "examples" / "models" / "paper_rotor.toml")
print(model, f"{model.total_mass:.3f} kg, nodes at z =", np.round(model.node_positions, 4))

# %% [markdown]
# ## Statics
# With integral action the magnetic bearings hold their sensors at zero: the shaft only bends
# between them. `frozen_at` evaluates them as springs K_amb(Ω), the paper's treatment.

# %%
consistent = model.statics()
frozen = model.statics(frozen_at=838.0)
disk = int(model.disk_nodes[0])
print(f"disk sag: {consistent['displacements'][disk, 1] * 1e6:.4f} µm (sensors held), "
      f"{frozen['displacements'][disk, 1] * 1e6:.4f} µm (K_amb(838) frozen)")
print("bearing forces fy [N]:", consistent["support_forces"][:, 1])

# %% [markdown]
# ## Modes at 838 rad/s
# The exact AMB closed loop (controller, amplifier and delay states). Eigenvalues are complex
# numpy arrays; whirl directions come as strings.

# %%
modal = model.modal(838.0, modes=6)
modes = modal["modes"]
for wd, zeta, whirl in zip(modes["damped_frequency"], modes["damping_ratio"], modes["whirl"]):
    print(f"  {wd:10.2f} rad/s  ζ = {zeta:+.4f}  {whirl}")
print("stable:", modal["stability"]["stable"],
      f"(max Re λ = {modal['stability']['max_real_part']:.1f} 1/s)")

# %% [markdown]
# ## Campbell diagram
# Branches tracked over the speeds, critical speeds of the 1X line, refined.

# %%
speeds = np.linspace(0.0, 3000.0, 31)
campbell = model.campbell(speeds, modes=4, orders=[1.0])
critical = campbell["critical_speeds"]
for speed, whirl in zip(critical["speed"], critical["whirl"]):
    print(f"  critical speed {speed:8.2f} rad/s ({speed * 30 / np.pi:7.1f} rpm), {whirl}")

# %% [markdown]
# ## Unbalance response
# The model's [[unbalance]] (the disk's 5e-5 m eccentricity), with a probe at the disk along x.

# %%
sweep = np.linspace(100.0, 3000.0, 59)
response = model.unbalance(sweep, nodes=[disk], probes=[(disk, 0.0)])
amplitude = np.abs(response["x"][:, 0])
print(f"disk x amplitude at 838 rad/s: {np.interp(838.0, sweep, amplitude) * 1e6:.3f} µm, "
      f"largest {amplitude.max() * 1e6:.3f} µm at {sweep[amplitude.argmax()]:.0f} rad/s")
for peak in response["report"]["probes"][0]["peaks"]:
    print(f"  peak at {peak['speed']:.1f} rad/s: {peak['amplitude'] * 1e6:.3f} µm")

# %% [markdown]
# ## Figures (if matplotlib is installed)

# %%
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
    print("matplotlib is not installed: no figures")

if plt is not None:
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    left.plot(speeds, campbell["branches"]["damped_frequency"].T)
    left.plot(speeds, speeds, "k--", label="1X")
    left.set(xlabel="speed [rad/s]", ylabel="damped frequency [rad/s]", title="Campbell")
    left.legend()
    right.semilogy(sweep, amplitude * 1e6)
    right.set(xlabel="speed [rad/s]", ylabel="disk x amplitude [µm]", title="Unbalance")
    out = ROOT / "target" / "quickstart.png"
    out.parent.mkdir(exist_ok=True)
    fig.savefig(out, dpi=100)
    print("wrote", out)
