#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "TestTempDir.hpp"
#include "rover/core/Error.hpp"
#include <Eigen/LU>

#include "rover/terrain/Terrain.hpp"

using namespace rover;
using namespace rover::terrain;

TEST(Terrain, FlatInYUpWorld) {
  const FlatTerrain t(0.2, yUpWorld());
  const auto g = t.below(Vec3(1.0, 5.0, -3.0));
  EXPECT_TRUE(g.p_W.isApprox(Vec3(1.0, 0.2, -3.0)));
  EXPECT_TRUE(g.n_W.isApprox(Vec3::UnitY()));
  EXPECT_TRUE(t.up().isApprox(Vec3::UnitY()));
  EXPECT_NEAR(yUpWorld().determinant(), 1.0, 1e-15);
}

TEST(Terrain, InclinedPlaneHeightAndNormal) {
  const double slope = 15.0 * M_PI / 180.0;
  const InclinedPlane t(slope, Eigen::Vector2d(1.0, 1.0), 0.5);
  const Vec3 p(2.0, 2.0, 10.0);
  const auto g = t.below(p);
  EXPECT_NEAR(g.p_W.z(), 0.5 + std::tan(slope) * (2.0 + 2.0) / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(std::acos(g.n_W.dot(Vec3::UnitZ())), slope, 1e-12);  // normal tilted by the slope
  EXPECT_LT(g.n_W.dot(Vec3(1, 1, 0).normalized()), 0.0);            // and leaning downhill
}

TEST(Terrain, StepObstacle) {
  const StepTerrain t(0.1, Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(1.0, 0.0));
  EXPECT_EQ(t.height(0.99, 0.0), 0.0);
  EXPECT_EQ(t.height(1.0, 3.0), 0.1);
  EXPECT_NEAR(t.distancePastEdge(1.25, 7.0), 0.25, 1e-15);
}

// Bilinear interpolation reproduces a plane (and any bilinear surface) exactly.
TEST(Terrain, HeightFieldIsExactOnBilinearSurfaces) {
  auto f = [](double x, double y) { return 0.3 + 0.1 * x - 0.2 * y + 0.05 * x * y; };
  std::vector<double> h;
  const int nx = 5, ny = 4;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) h.push_back(f(-1.0 + 0.5 * i, 2.0 + 0.25 * j));
  const HeightField t(-1.0, 2.0, 0.5, 0.25, nx, ny, h);
  for (double x : {-1.0, -0.3, 0.0, 0.77, 1.0})
    for (double y : {2.0, 2.1, 2.5, 2.75}) {
      EXPECT_NEAR(t.height(x, y), f(x, y), 1e-14);
    }
  // Gradient inside a cell: exact for the bilinear surface.
  const auto g = t.gradient(0.1, 2.3);
  EXPECT_NEAR(g.x(), 0.1 + 0.05 * 2.3, 1e-12);
  EXPECT_NEAR(g.y(), -0.2 + 0.05 * 0.1, 1e-12);
}

TEST(Terrain, HeightFieldFileAndItsErrors) {
  const rover::test::TestTempDir dir("terrain");
  const auto good = dir / "good.csv";
  std::ofstream(good) << "# test grid\nx0_m,y0_m,dx_m,dy_m,nx,ny\n0,0,1,1,3,2\n0,0.1,0.2\n0.3,0.4,0.5\n";
  const auto hf = loadHeightField(good);
  EXPECT_NEAR(hf->height(1.5, 0.5), 0.5 * (0.1 + 0.2) * 0.5 + 0.5 * (0.4 + 0.5) * 0.5, 1e-15);
  auto expectError = [&](const std::string& text, int line, const std::string& field) {
    const auto bad = dir / "bad.csv";
    std::ofstream(bad) << text;
    try {
      loadHeightField(bad);
      FAIL() << "expected an InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  expectError("x0_m,y0_m,dx_m,dy_m,nx,ny\n0,0,1,1,3,2\n0,x,0.2\n0.3,0.4,0.5\n", 3, "height[1]");
  expectError("x0_m,y0_m,dx_m,dy_m,nx,ny\n0,0,-1,1,3,2\n0,0,0\n0,0,0\n", 2, "dx_m");
  expectError("x0_m,y0_m,dx_m,dy_m,nx,ny\n0,0,1,1,3,2\n0,0,0\n", 3, "");
  expectError("x0,y0_m,dx_m,dy_m,nx,ny\n0,0,1,1,3,2\n0,0,0\n0,0,0\n", 1, "x0");
}
