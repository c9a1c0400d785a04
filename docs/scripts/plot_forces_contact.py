#!/usr/bin/python3
"""Pictures for docs/physics.md, made from the telenano command line.

    /usr/bin/python3 docs/scripts/plot_forces_contact.py [build/bin/telenano]

Writes docs/images/forces-thesis-6.3.4.png, docs/images/contact-models-si-si.png
and docs/images/md-pulloff-vs-lambda.png. Needs python3-matplotlib (Debian).
"""
import csv
import io
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "bin", "telenano")
OUT = os.path.join(ROOT, "docs", "images")


def run(*args):
    return subprocess.run([BIN, *args], check=True, capture_output=True, text=True).stdout


def table(*args):
    rows = list(csv.DictReader(io.StringIO(run(*args))))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def forces_figure():
    h = ",".join(f"{x * 1e-10:.6g}" for x in range(2, 301))  # 0.2 .. 30 nm
    app = table("forces", "--preset", "thesis-6.3.4", "--phase", "approach", "--h-m", h)
    ret = table("forces", "--preset", "thesis-6.3.4", "--phase", "retract", "--h-m", h)
    nm = [x * 1e9 for x in app["h_m"]]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for key, label in (("F_cap_N", "capillary"), ("F_vdw_N", "van der Waals (LJ)"), ("F_el_N", "electrostatic")):
        a.semilogy(nm, [abs(f) * 1e9 if f != 0 else float("nan") for f in app[key]], label=label)
    a.set_xlabel("separation h (nm)")
    a.set_ylabel("|F| (nN), attractive")
    a.set_title("thesis-6.3.4, approach: |F_cap| > |F_vdw| > |F_el|")
    a.legend()
    a.grid(True, which="both", alpha=0.3)
    b.plot(nm, [f * 1e9 for f in app["F_total_N"]], label="approach")
    b.plot(nm, [f * 1e9 for f in ret["F_total_N"]], "--", label="retract")
    b.set_xlabel("separation h (nm)")
    b.set_ylabel("F_total (nN)")
    b.set_title("meniscus forms at L_l = 10 nm, breaks at 12.1 nm")
    b.set_xlim(0, 20)
    b.legend()
    b.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "forces-thesis-6.3.4.png"), dpi=90)


def contact_figure():
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for model, style in (("hertz", ":"), ("dmt", "-."), ("jkr", "--"), ("md", "-")):
        t = table("contact", "--preset", "thesis-si-si", "--model", model, "--table", "--points", "301")
        s = json.loads(run("contact", "--preset", "thesis-si-si", "--model", model))
        a.plot([d * 1e9 for d in t["delta_m"]], [p * 1e9 for p in t["P_N"]], style, label=model)
        b.plot([p * 1e9 for p in t["P_N"]], [x * 1e9 for x in t["a_m"]], style, label=model)
        b.plot([s["pulloff_N"] * 1e9], [s["contact_radius_at_pulloff_m"] * 1e9], "ko", ms=4)
    a.set_xlabel("penetration delta (nm)")
    a.set_ylabel("load P (nN)")
    a.set_title("thesis-si-si (lambda = 0.329): load vs penetration")
    a.set_xlim(-0.15, 0.4)
    a.set_ylim(-35, 60)
    a.axhline(0, color="k", lw=0.5)
    a.legend()
    a.grid(True, alpha=0.3)
    b.set_xlabel("load P (nN)")
    b.set_ylabel("contact radius a (nm)")
    b.set_title("contact radius vs load (dots: pull-off)")
    b.set_xlim(-35, 60)
    b.legend()
    b.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "contact-models-si-si.png"), dpi=90)


def lambda_figure():
    # lambda is proportional to 1/z0 and to E*^(-2/3): sweep z0 (within its
    # bounds), then the modulus of both Si bodies, from the Si/Si inputs.
    base = json.loads(run("contact", "--preset", "thesis-si-si", "--model", "md"))
    lam0, piwR = base["maugis_lambda"], math.pi * 0.144 * 30e-9
    lams, pulls = [], []
    for k in range(-30, 31):
        lam = 10 ** (k / 10)
        z0 = min(max(1.98e-10 * lam0 / lam, 5e-11), 1e-8)
        rest = lam / (lam0 * 1.98e-10 / z0)
        E = min(max(110e9 * rest ** -1.5, 1e6), 2e12)
        s = json.loads(run("contact", "--model", "md", "--radius-m", "30e-9", "--E1-Pa", f"{E:.17g}", "--nu1", "0.27",
                           "--E2-Pa", f"{E:.17g}", "--nu2", "0.27", "--work-J-per-m2", "0.144", "--z0-m", f"{z0:.17g}"))
        lams.append(s["maugis_lambda"])
        pulls.append(-s["pulloff_N"] / piwR)
    fit = [7 / 4 - 0.25 * (4.04 * l ** 1.4 - 1) / (4.04 * l ** 1.4 + 1) for l in lams]
    fig, a = plt.subplots(figsize=(5.5, 4))
    a.semilogx(lams, pulls, "-", label="MD, exact (telenano contact)")
    a.semilogx(lams, fit, "--", label="Carpick-Ogletree-Salmeron fit")
    a.axhline(2.0, color="gray", lw=0.8, ls=":")
    a.axhline(1.5, color="gray", lw=0.8, ls=":")
    a.plot([lam0], [-base["pulloff_N"] / piwR], "ko", ms=4, label=f"Si/Si, lambda = {lam0:.3f}")
    a.set_xlabel("Maugis lambda")
    a.set_ylabel("|P_pull-off| / (pi w R)")
    a.set_title("DMT (2) to JKR (1.5)")
    a.legend()
    a.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "md-pulloff-vs-lambda.png"), dpi=90)


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    forces_figure()
    contact_figure()
    lambda_figure()
    print("wrote", OUT)
