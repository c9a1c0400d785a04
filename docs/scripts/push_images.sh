#!/bin/sh
# The pictures of docs/pushing.md Secs. 6-7 (simulated histories and sweeps),
# from the project's own command:
#   docs/scripts/push_images.sh build/bin/telenano
set -e
telenano=${1:-build/bin/telenano}
out=docs/images
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
push() { "$telenano" push --preset thesis-7.5.4 "$@" > /dev/null; }
sliding=friction_static_tip_particle=0.8,friction_kinetic_tip_particle=0.8,friction_static_particle_substrate=0.1,friction_kinetic_particle_substrate=0.07
# The preset itself (it rolls: mu_ta = 0.3 gives way before the substrate).
push --distance-m 0.4e-6 --plot $out/push-thesis-rolling.png -o "$tmp/thesis.csv"
# The three behaviours (Sec. 6).
push --set $sliding --distance-m 1e-6 --plot $out/push-sliding.png -o "$tmp/sliding.csv"
push --set friction_static_tip_particle=0.8,friction_kinetic_tip_particle=0.8,friction_static_particle_substrate=0.15,friction_kinetic_particle_substrate=0.05,friction_slip_weakening_distance_m=1e-9 \
  --distance-m 1e-6 --plot $out/push-stick-slip.png -o "$tmp/stick-slip.csv"
push --set friction_static_tip_particle=0.2,friction_kinetic_tip_particle=0.2,particle_out_of_roundness=0.002 \
  --plot $out/push-rolling.png -o "$tmp/rolling.csv"
# The sweeps of Figs. 7.16-7.19 (Sec. 7), 0.5 um pushes from the sliding set.
push --set $sliding --distance-m 0.5e-6 --sweep cantilever_tilt_deg=5:30:11 --plot $out/push-sweep-alpha.png -o "$tmp/a.csv"
push --set $sliding --distance-m 0.5e-6 --sweep push_contact_angle_deg=10:70:13 --plot $out/push-sweep-beta.png -o "$tmp/b.csv"
push --set $sliding --distance-m 0.5e-6 --sweep friction_static_particle_substrate=0.07:0.7:10 --plot $out/push-sweep-mu.png -o "$tmp/m.csv"
push --set $sliding --distance-m 0.5e-6 --sweep particle_radius_m=0.25e-6:2e-6:8 --plot $out/push-sweep-ra.png -o "$tmp/r.csv"
