// Benchmark: the Maugis-Dugdale contact, exact solver and tabulated fast
// path (physics/contact/contact_md_table.hpp). For each lambda: the exact solver's
// time per point (displacement control), the table's build time, its
// evaluations per second on one core and its largest error against the
// exact solution over a dense, seeded check (load relative to
// max(|P|, pi w R), radius relative to max(a, a_unit); also the plain
// relative load error where |P| > 1e-3 pi w R).
#include <cmath>
#include <random>
#include <vector>

#include "app/bench/bench.hpp"
#include "physics/contact/contact.hpp"
#include "physics/contact/contact_md_table.hpp"

namespace telenano::app {

namespace {

// Si/Si (thesis-si-si) with z0 scaled so that the Maugis lambda is `lambda`.
physics::ContactInputs si_si_with_lambda(double lambda) {
  physics::ContactInputs in;
  in.radius_m = 30e-9;
  in.reduced_modulus_Pa = physics::reduced_modulus_Pa(110e9, 0.27, 110e9, 0.27);
  in.work_J_per_m2 = 0.144;
  in.z0_m = 1.98e-10;
  if (lambda > 0)
    in.z0_m *= physics::maugis_lambda(in.radius_m, in.work_J_per_m2, in.reduced_modulus_Pa, in.z0_m, in.sigma0) / lambda;
  return in;
}

json::Value bench_one(double lambda, const BenchOptions& options) {
  const physics::ContactInputs in = si_si_with_lambda(lambda);
  json::Value out;
  out["maugis_lambda"] = physics::maugis_lambda(in.radius_m, in.work_J_per_m2, in.reduced_modulus_Pa, in.z0_m, in.sigma0);

  // Exact solver: model construction (pull-off etc.) and per-point solves.
  double t0 = now_s();
  const auto model = physics::make_contact_model(physics::ContactModelKind::md, in);
  out["exact_model_build_ms"] = 1e3 * (now_s() - t0);
  const double d_min = model->min_penetration_m(), d_span = 5e-9 - d_min;
  const int exact_points = options.quick ? 200 : 5000;
  double sink = 0;
  t0 = now_s();
  for (int i = 0; i < exact_points; ++i) sink += model->at_penetration(d_min + d_span * (i + 0.5) / exact_points).load_N;
  out["exact_us_per_point"] = 1e6 * (now_s() - t0) / exact_points;
  do_not_optimize(sink);

  // Table build.
  t0 = now_s();
  const physics::MdTable table(in);
  out["table_build_ms"] = 1e3 * (now_s() - t0);
  out["table_nodes"] = physics::MdTable::Options{}.nodes;
  out["table_max_penetration_m"] = table.max_penetration_m();

  // Throughput: a ring of penetrations over the physical range (separation
  // to 5 nm), evaluated in sequence as the loop would; median of 5 runs.
  std::vector<double> ring(4096);
  for (std::size_t i = 0; i < ring.size(); ++i)
    ring[i] = d_min + d_span * std::fmod(0.6180339887498949 * double(i), 1.0);
  const long long evals = options.quick ? 2'000'000 : 50'000'000;
  std::vector<double> rates;
  for (int rep = 0; rep < (options.quick ? 1 : 5); ++rep) {
    double acc = 0;
    t0 = now_s();
    for (long long i = 0; i < evals; ++i) acc += table.at_penetration(ring[static_cast<std::size_t>(i) & 4095]).load_N;
    rates.push_back(double(evals) / (now_s() - t0));
    do_not_optimize(acc);
  }
  out["table_evaluations_per_s"] = percentiles(rates).median;

  // Accuracy: dense seeded check in the table's variable, crowded near the
  // separation point, against the exact solver.
  const physics::md::Solver<double>& exact = table.solver();
  const double D_min = exact.fixed_grip().D;
  const double q_max = std::sqrt(table.max_penetration_m() / table.units().delta_m - D_min);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const int checks = options.quick ? 2000 : 100000;
  double worst_P = 0, worst_A = 0, worst_plain = 0;
  for (int i = 0; i < checks; ++i) {
    const double u = uniform(rng);
    const double q = i % 2 ? q_max * u : 0.5 * u * u * u;
    const double D = D_min + q * q;
    double P, A, dP;
    table.eval_dimless(D, P, A, dP);
    physics::md::Point<double> e;
    exact.at_penetration(D, e);
    worst_P = std::max(worst_P, std::abs(P - e.P) / std::max(std::abs(e.P), 1.0));
    worst_A = std::max(worst_A, std::abs(A - e.A) / std::max(e.A, 1.0));
    if (std::abs(e.P) > 1e-3) worst_plain = std::max(worst_plain, std::abs(P - e.P) / std::abs(e.P));
  }
  out["check_points"] = checks;
  out["max_rel_err_load"] = worst_P;
  out["max_rel_err_contact_radius"] = worst_A;
  out["max_plain_rel_err_load_where_abs_P_gt_1e-3_piwR"] = worst_plain;
  return out;
}

}  // namespace

json::Value bench_md(const BenchOptions& options) {
  json::Value out;
  out["lambda_0.001"] = bench_one(1e-3, options);
  out["si_si"] = bench_one(0, options);  // the thesis-si-si inputs, lambda = 0.329
  out["lambda_1"] = bench_one(1.0, options);
  out["lambda_1000"] = bench_one(1e3, options);
  return out;
}

}  // namespace telenano::app
