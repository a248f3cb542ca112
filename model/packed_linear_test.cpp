#include "curbside/model/packed_linear.hpp"

#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "curbside/model/aligned_buffer.hpp"

namespace curbside {
namespace {

// Naive y = x Wᵀ + b in double for every shape class the kernel dispatches on: partial row
// tiles, partial panels, out not a multiple of 16, and the accumulate epilogue.
void check(int rows, int in, int out, Epilogue e) {
  std::mt19937 gen(static_cast<unsigned>(rows * 1000 + in * 10 + out));
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> w(static_cast<size_t>(out) * in), b(out), x(static_cast<size_t>(rows) * in);
  for (auto& v : w) v = u(gen);
  for (auto& v : b) v = u(gen);
  for (auto& v : x) v = u(gen);
  AlignedBuffer pw(packed_weight_floats(in, out)), pb(pad16(out));
  pack_linear(w.data(), b.data(), out, in, pw.data(), pb.data());
  const int ldx = in + 3;  // deliberately not a multiple of 16
  AlignedBuffer xb(static_cast<size_t>(rows) * ldx);
  for (int r = 0; r < rows; ++r)
    for (int k = 0; k < in; ++k) xb.data()[r * ldx + k] = x[r * in + k];
  const int ldy = pad16(out) + 16;
  AlignedBuffer y(static_cast<size_t>(rows) * ldy);
  for (size_t i = 0; i < y.size(); ++i) y.data()[i] = 0.5f;
  PackedLinear L{in, out, pad16(out), pw.data(), pb.data()};
  linear_forward(L, xb.data(), ldx, rows, y.data(), ldy, e);
  for (int r = 0; r < rows; ++r) {
    for (int o = 0; o < pad16(out); ++o) {
      double ref = 0;
      if (o < out) {
        ref = b[o];
        for (int k = 0; k < in; ++k) ref += static_cast<double>(x[r * in + k]) * w[static_cast<size_t>(o) * in + k];
      }
      if (e == Epilogue::accumulate) ref += 0.5;
      ASSERT_NEAR(y.data()[r * ldy + o], ref, 1e-4)
          << "rows " << rows << " in " << in << " out " << out << " at " << r << "," << o;
    }
    EXPECT_EQ(y.data()[r * ldy + pad16(out)], 0.5f) << "wrote past out_pad";
  }
}

TEST(PackedLinear, MatchesNaiveProductForAllTileShapes) {
  for (int rows : {1, 2, 5, 6, 7, 13, 48, 49, 100}) {
    for (int out : {1, 8, 16, 33, 64, 80, 128, 200}) check(rows, 37, out, Epilogue::store);
  }
}

TEST(PackedLinear, AccumulateAddsToTheOutput) {
  check(9, 128, 128, Epilogue::accumulate);
  check(4, 512, 48, Epilogue::accumulate);
}

TEST(PackedLinear, NoBiasMeansZeroBias) {
  std::vector<float> w{1, 2, 3, 4};  // [2,2]
  AlignedBuffer pw(packed_weight_floats(2, 2)), pb(16);
  pack_linear(w.data(), nullptr, 2, 2, pw.data(), pb.data());
  AlignedBuffer x(16), y(16);
  x.data()[0] = 1.0f;
  x.data()[1] = 1.0f;
  linear_forward(PackedLinear{2, 2, 16, pw.data(), pb.data()}, x.data(), 16, 1, y.data(), 16, Epilogue::store);
  EXPECT_FLOAT_EQ(y.data()[0], 3.0f);
  EXPECT_FLOAT_EQ(y.data()[1], 7.0f);
}

}  // namespace
}  // namespace curbside
