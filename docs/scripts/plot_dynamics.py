#!/usr/bin/python3
"""Pictures for docs/physics.md sections 4 and 5, made from the telenano
command line (force-curve, stage-step).

    /usr/bin/python3 docs/scripts/plot_dynamics.py [build/bin/telenano]

Writes docs/images/dynamics-*.png. Needs python3-matplotlib (Debian).
"""
import csv
import json
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "bin", "telenano")
OUT = os.path.join(ROOT, "docs", "images")
TMP = tempfile.mkdtemp(prefix="telenano-docs-")
# Adhesion from the contact model only (no capillary, negligible vdW).
CONTACT_ONLY = "liquid_surface_tension_J_per_m2=0,hamaker_J=1e-22"


def run(cmd, *args):
    """Runs `telenano CMD ARGS -o tmp.csv`; returns (summary JSON, columns)."""
    path = os.path.join(TMP, "out.csv")
    out = subprocess.run([BIN, cmd, *args, "-o", path], check=True, capture_output=True, text=True).stdout
    with open(path) as f:
        rows = list(csv.DictReader(f))
    cols = {k: [r[k] for r in rows] for k in rows[0]}
    for k in cols:
        if k != "phase":
            cols[k] = [float(v) for v in cols[k]]
    return json.loads(out), cols


def branch(c, phase):
    idx = [i for i, p in enumerate(c["phase"]) if p == phase]
    return [c["z_m"][i] * 1e9 for i in idx], [c["F_N"][i] * 1e9 for i in idx]


def force_curves_figure():
    cases = [
        ("thesis-si-si as given: capillary-dominant (Fig. 6.11a)", []),
        ("no capillary: vdW + MD contact", ["--set", "liquid_surface_tension_J_per_m2=0"]),
        ("Fig. 6.12a tuning: gamma_L = 0.45 J/m^2, e = 20 nm",
         ["--set", "liquid_surface_tension_J_per_m2=0.45,meniscus_formation_distance_m=40e-9,liquid_film_thickness_m=20e-9,"
                   "force_curve_max_load_N=100e-9"]),
    ]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    for a, (title, extra) in zip(axes, cases):
        s, c = run("force-curve", "--preset", "thesis-si-si", "--model", "md", *extra)
        za, fa = branch(c, "approach")
        zr, fr = branch(c, "retract")
        a.plot(za, fa, label="approach")
        a.plot(zr, fr, "--", label="retract")
        if s["jump_in_z_m"] is not None:
            a.axvline(s["jump_in_z_m"] * 1e9, color="gray", lw=0.6, ls=":")
        a.axhline(s["pulloff_N"] * 1e9, color="gray", lw=0.6, ls=":")
        a.set_title(title, fontsize=10)
        a.set_xlabel("base gap z (nm)")
        a.set_ylabel("F = k_c zeta (nN)")
        a.text(0.97, 0.95, f"jump-in z = {s['jump_in_z_m'] * 1e9:.2f} nm\npull-off {s['pulloff_N'] * 1e9:.1f} nN\n"
               f"slope {s['contact_slope_N_per_m']:.2f} N/m\nhysteresis {s['hysteresis_J'] * 1e18:.0f} aJ",
               transform=a.transAxes, ha="right", va="top", fontsize=8)
        a.grid(True, alpha=0.3)
        a.legend(loc="lower right", fontsize=8)
    axes[0].set_xlim(-8, 25)
    axes[1].set_xlim(-8, 10)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "dynamics-force-curves-si-si.png"), dpi=80)


def models_figure():
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    for i, (model, style) in enumerate((("hertz", ":"), ("dmt", "-."), ("jkr", "--"), ("md", "-"))):
        s, c = run("force-curve", "--preset", "thesis-si-si", "--model", model, "--set", CONTACT_ONLY)
        zr, fr = branch(c, "retract")
        za, fa = branch(c, "approach")
        a.plot(zr, fr, style, color=f"C{i}", label=f"{model}: pull-off {s['pulloff_N'] * 1e9:.1f} nN")
        b.plot(za, fa, "-", color=f"C{i}", lw=0.6, alpha=0.6)
        b.plot(zr, fr, style, color=f"C{i}", lw=1.5, label=f"{model} (thin: approach)")
    a.set_title("thesis-si-si unloading, adhesion of the contact model only", fontsize=10)
    a.set_xlabel("base gap z (nm)")
    a.set_ylabel("F (nN)")
    a.grid(True, alpha=0.3)
    a.legend(fontsize=8)
    b.set_title("near contact: JKR/MD hold on past a0 (the neck)", fontsize=10)
    b.set_xlim(-1.5, 4.5)
    b.set_ylim(-30, 15)
    b.set_xlabel("base gap z (nm)")
    b.grid(True, alpha=0.3)
    b.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "dynamics-models-si-si.png"), dpi=80)


def moduli_figure():
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    moduli = [1e9, 5e9, 20e9, 70e9, 169e9, 1e12]
    slopes = []
    for e_s in moduli:
        s, c = run("force-curve", "--preset", "thesis-si-si", "--model", "md",
                   "--set", f"{CONTACT_ONLY},sample_youngs_modulus_Pa={e_s:g}")
        zr, fr = branch(c, "retract")
        a.plot(zr, fr, label=f"E_s = {e_s / 1e9:g} GPa")
        slopes.append(s["contact_slope_N_per_m"])
    z = [-6.5, 0.198]
    a.plot(z, [-8 * (x - 0.198) for x in z], "k:", label="rigid sample (slope k_c)")
    a.set_title("MD unloading curves, Si tip on samples of modulus E_s", fontsize=10)
    a.set_xlabel("base gap z (nm)")
    a.set_ylabel("F (nN)")
    a.set_xlim(-13, 5)
    a.grid(True, alpha=0.3)
    a.legend(fontsize=8)
    b.semilogx([m / 1e9 for m in moduli], slopes, "o-")
    b.axhline(8.0, color="k", ls=":", label="k_c = 8 N/m")
    b.axhline(8.5, color="gray", ls="--", lw=0.8, label="thesis' measured 8.5 N/m (Si)")
    b.set_xlabel("E_s (GPa)")
    b.set_ylabel("unloading slope -dF/dz (N/m)")
    b.set_title("slope of the upper half of the unloading curve", fontsize=10)
    b.grid(True, which="both", alpha=0.3)
    b.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "dynamics-unloading-moduli.png"), dpi=80)


def dynamic_figure():
    sq, q = run("force-curve", "--preset", "thesis-si-si", "--model", "md", "--set", "liquid_surface_tension_J_per_m2=0")
    sd, d = run("force-curve", "--preset", "thesis-si-si", "--model", "md", "--set", "liquid_surface_tension_J_per_m2=0",
                "--mode", "dynamic")
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    # A short approach sampled every 0.05 ns of travel (50 ns of time), to
    # resolve the ringing in contact (about 1 MHz against the stiff contact).
    fine = ["--set", "vdw_form=inverse-square,liquid_surface_tension_J_per_m2=0,force_curve_start_gap_m=1.5e-9,force_curve_max_load_N=3e-9,"
                     "force_curve_step_m=5e-14"]
    sf, f = run("force-curve", "--preset", "thesis-si-si", "--model", "md", "--mode", "dynamic", *fine)
    sfq, fq = run("force-curve", "--preset", "thesis-si-si", "--model", "md", *fine)
    for c, style, label, width in ((f, "-", "dynamic", 0.6), (fq, "k--", "quasi-static", 1.0)):
        t0 = next(t for t, z in zip(c["t_s"], c["z_m"]) if z <= sf["jump_in_z_m"]) * 1e3
        win = [(t * 1e3 - t0, v * 1e9) for t, v, p in zip(c["t_s"], c["F_N"], c["phase"])
               if p == "approach" and -0.02 <= t * 1e3 - t0 <= 0.25]
        a.plot([w[0] for w in win], [w[1] for w in win], style, lw=width, label=label)
    a.set_xlabel("time after the jump-in (ms)")
    a.set_ylabel("F (nN)")
    a.set_title("jump to contact (Eq. 6.1 vdW, MD): k_c = 8 N/m, f_r = 150 kHz, Q_c = 100", fontsize=10)
    a.grid(True, alpha=0.3)
    a.legend(fontsize=8)
    for c, style, label in ((q, "k--", "quasi-static"), (d, "-", "dynamic, 1 um/s")):
        zr, fr = branch(c, "retract")
        b.plot(zr, fr, style, lw=1, label=label)
    b.set_xlim(-2, 6)
    b.set_xlabel("base gap z (nm)")
    b.set_ylabel("F (nN)")
    b.set_title(f"retract: pull-off {sq['pulloff_N'] * 1e9:.2f} nN (quasi-static), "
                f"{sd['pulloff_N'] * 1e9:.2f} nN (dynamic)", fontsize=10)
    b.grid(True, alpha=0.3)
    b.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "dynamics-dynamic-vs-quasi-static.png"), dpi=80)


def stage_figure():
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    for axis, colour in (("x", "C0"), ("z", "C1")):
        s, c = run("stage-step", "--preset", "thesis-6.7.1", "--axis", axis, "--duration-s", "0.08")
        t = [v * 1e3 for v in c["t_s"]]
        a.plot(t, [(v - 40e-6) * 1e9 for v in c["measured_m"]], color=colour, lw=0.5, alpha=0.5)
        a.plot(t, [(v - 40e-6) * 1e9 for v in c["position_m"]], color=colour,
               label=f"{axis}: settles in {s['settling_time_s'] * 1e3:.1f} ms (thin: LVDT reading)")
    a.set_xlabel("t (ms)")
    a.set_ylabel("position - 40 um (nm)")
    a.set_title("closed loop, 0.5 um step (Fig. 3.17)", fontsize=10)
    a.grid(True, alpha=0.3)
    a.legend(fontsize=8)
    s, c = run("stage-step", "--preset", "thesis-6.7.1", "--set", "stage_control=open-loop", "--duration-s", "0.15")
    b.plot([v * 1e3 for v in c["t_s"]], [(v - 40e-6) * 1e9 for v in c["position_m"]], label="actual position")
    b.axhline(500, color="gray", ls=":", lw=0.8, label="drive (40.5 um)")
    b.axhline(0, color="gray", ls="--", lw=0.8, label="drive before the step (40 um)")
    b.set_xlabel("t (ms)")
    b.set_ylabel("position - 40 um (nm)")
    b.set_title("open loop, drive 40 -> 40.5 um: Q = 20 ringing; the 4 % hysteresis\n"
                "puts the stage 0.8 um off its drive and shortens the step", fontsize=9)
    b.legend(fontsize=8, loc="center right")
    b.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "dynamics-stage-step.png"), dpi=80)


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    force_curves_figure()
    models_figure()
    moduli_figure()
    dynamic_figure()
    stage_figure()
    print("wrote", OUT)
