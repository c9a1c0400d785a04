// The MD fast path (contact_md_table.hpp) against the exact solver: the
// required 1e-4 relative (relative to max(|P|, pi w R) for the load and to
// max(a, a_unit) for the contact radius, since a relative error is
// meaningless where the load crosses zero) over a dense, seeded check, for
// lambda across [1e-3, 1e3]; its stiffness; detachment; the fallback
// beyond the table. Speed is measured by `telenano bench md`, not here.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include "physics/contact/contact.hpp"
#include "physics/contact/contact_md_table.hpp"
#include "physics/core/error.hpp"

using namespace telenano;
using namespace telenano::physics;

// Counting replacement of the global allocation functions (for this test
// binary): the real-time calls must not allocate.
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

// Si/Si inputs with z0 scaled so that the Maugis lambda is `lambda`.
ContactInputs inputs_for_lambda(double lambda) {
  ContactInputs in;
  in.radius_m = 30e-9;
  in.reduced_modulus_Pa = reduced_modulus_Pa(110e9, 0.27, 110e9, 0.27);
  in.work_J_per_m2 = 0.144;
  in.z0_m = 1.98e-10;
  in.z0_m *= maugis_lambda(in.radius_m, in.work_J_per_m2, in.reduced_modulus_Pa, in.z0_m, in.sigma0) / lambda;
  return in;
}

}  // namespace

TEST(MdTable, WithinOneInTenThousandOfTheExactSolution) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (double lambda : {1e-3, 0.1, 0.329, 1.0, 10.0, 1e3}) {
    const MdTable table(inputs_for_lambda(lambda));
    ASSERT_NEAR(table.lambda(), lambda, 1e-9 * lambda);
    const md::Solver<double>& exact = table.solver();
    const double D_min = exact.fixed_grip().D;
    double worst_P = 0, worst_A = 0;
    for (int i = 0; i < 3000; ++i) {
      // Half the points crowd the separation point, where the curve turns.
      const double q = i < 1500 ? 0.5 * std::pow(uniform(rng), 3) : 100 * uniform(rng);
      const double D = D_min + q * q;
      double P, A, dP;
      ASSERT_TRUE(table.eval_dimless(D, P, A, dP));
      md::Point<double> e;
      ASSERT_TRUE(exact.at_penetration(D, e));
      worst_P = std::max(worst_P, std::abs(P - e.P) / std::max(std::abs(e.P), 1.0));
      worst_A = std::max(worst_A, std::abs(A - e.A) / std::max(e.A, 1.0));
    }
    EXPECT_LT(worst_P, 1e-4) << "lambda " << lambda;
    EXPECT_LT(worst_A, 1e-4) << "lambda " << lambda;
  }
}

TEST(MdTable, SiUnitsStiffnessAndDetachment) {
  const ContactInputs in = inputs_for_lambda(0.329);
  const MdTable table(in);
  const auto model = make_contact_model(ContactModelKind::md, in);
  const double scale = std::abs(model->pulloff_N());
  EXPECT_NEAR(table.min_penetration_m(), model->min_penetration_m(), 1e-12 * std::abs(model->min_penetration_m()));
  for (double d : {0.5 * table.min_penetration_m(), 0.0, 0.2e-9, 2e-9}) {
    const MdTable::Result r = table.at_penetration(d);
    const ContactPoint p = model->at_penetration(d);
    ASSERT_TRUE(r.in_contact);
    EXPECT_NEAR(r.load_N, p.load_N, 1e-4 * std::max(std::abs(p.load_N), scale)) << d;
    EXPECT_NEAR(r.contact_radius_m, p.contact_radius_m, 1e-4 * std::max(p.contact_radius_m, maugis_units(in).a_m));
    // Stiffness dP/d delta against a central difference of the exact model
    // (step 1e-4 of the range: truncation ~1e-8, rounding ~1e-12 relative).
    const double step = 1e-4 * 1e-9;
    const double fd = (model->at_penetration(d + step).load_N - model->at_penetration(d - step).load_N) / (2 * step);
    EXPECT_NEAR(r.stiffness_N_per_m, fd, 1e-3 * std::abs(fd)) << d;
    EXPECT_GT(r.stiffness_N_per_m, 0);
  }
  EXPECT_FALSE(table.at_penetration(1.01 * table.min_penetration_m()).in_contact);
  // Beyond the tabulated range the exact solver answers.
  const double far = 2 * table.max_penetration_m();
  const MdTable::Result r = table.at_penetration(far);
  EXPECT_TRUE(r.in_contact);
  EXPECT_FALSE(r.in_table);
  EXPECT_NEAR(r.load_N, model->at_penetration(far).load_N, 1e-12 * r.load_N);
}

TEST(MdTable, RejectsZeroAdhesion) {
  ContactInputs in = inputs_for_lambda(1.0);
  in.work_J_per_m2 = 0;
  EXPECT_THROW(MdTable{in}, InputError);
}

TEST(MdTable, RealTimeCallsDoNotAllocate) {
  const ContactInputs in = inputs_for_lambda(0.329);
  const MdTable table(in);
  const auto md = make_contact_model(ContactModelKind::md, in);
  const auto jkr = make_contact_model(ContactModelKind::jkr, in);
  const long before = g_allocations.load();
  double sink = 0;
  for (int i = 0; i < 1000; ++i) {
    const double d = table.min_penetration_m() + 1e-12 * i;
    sink += table.at_penetration(d).load_N;
    sink += table.at_penetration(10 * table.max_penetration_m()).load_N;  // the exact fallback
    sink += md->at_penetration(d).load_N + md->at_load(1e-9 * i).contact_radius_m;
    sink += jkr->at_penetration(d).load_N;
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
  // The counter works: a vector allocates.
  std::vector<double> v(10);
  EXPECT_GT(g_allocations.load() - before, 0);
}
