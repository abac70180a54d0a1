// ode45's stage combinations (engine/solvers/sundials.hpp): linear_combination gives
// N_VLinearCombination_Serial's numbers bit for bit, in each of the library's three cases.
#include <gtest/gtest.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cstring>
#include <random>
#include <vector>

#include "engine/solvers/sundials.hpp"

namespace sundials_test {
namespace {

TEST(LinearCombination, IsTheLibrarysBitForBit) {
  SUNContext context = nullptr;
  ASSERT_EQ(SUNContext_Create(nullptr, &context), 0);
  std::mt19937 random(26);
  std::uniform_real_distribution<double> value(-3, 3);
  const long n = 5;
  for (int nvec = 3; nvec <= 9; ++nvec) {
    for (int kind = 0; kind < 3; ++kind) {  // z = c0 x0 + ...; x0 is z; x0 is z and c0 = 1
      std::vector<N_Vector> x(nvec), x_ours(nvec);
      std::vector<double> c(nvec);
      for (int i = 0; i < nvec; ++i) {
        x[i] = N_VNew_Serial(n, context);
        for (long j = 0; j < n; ++j) NV_Ith_S(x[i], j) = value(random);
        c[i] = value(random) * 1e-3;
      }
      NV_Ith_S(x[1], 2) = -0.0;
      c[nvec - 1] = 0;
      if (kind == 2) c[0] = 1;
      N_Vector z = kind == 0 ? N_VNew_Serial(n, context) : x[0];
      // Ours on copies of the same numbers.
      std::vector<std::vector<double>> copies(nvec);
      std::vector<const double*> pointers(nvec);
      for (int i = 0; i < nvec; ++i) {
        copies[i].assign(NV_DATA_S(x[i]), NV_DATA_S(x[i]) + n);
        pointers[i] = copies[i].data();
      }
      std::vector<double> ours(n, 7.0);
      double* out = kind == 0 ? ours.data() : copies[0].data();
      blockrun::linear_combination(nvec, c.data(), pointers.data(), kind != 0, out, n);
      ASSERT_EQ(N_VLinearCombination_Serial(nvec, c.data(), x.data(), z), 0);
      EXPECT_EQ(std::memcmp(out, NV_DATA_S(z), sizeof(double) * n), 0) << "nvec " << nvec << ", case " << kind;
      if (kind == 0) N_VDestroy(z);
      for (N_Vector v : x) N_VDestroy(v);
    }
  }
  SUNContext_Free(&context);
}

}  // namespace
}  // namespace sundials_test
