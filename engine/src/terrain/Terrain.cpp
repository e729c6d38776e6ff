#include "rover/terrain/Terrain.hpp"

#include <algorithm>
#include <cmath>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"

namespace rover::terrain {

Mat3 yUpWorld() {
  Mat3 R;
  R.col(0) = Vec3::UnitX();
  R.col(1) = -Vec3::UnitZ();
  R.col(2) = Vec3::UnitY();
  return R;
}

GroundPoint Terrain::below(const Vec3& p_W) const {
  const Vec3 p_T = R_WT_.transpose() * p_W;
  const double h = height(p_T.x(), p_T.y());
  const Eigen::Vector2d g = gradient(p_T.x(), p_T.y());
  const Vec3 n_T = Vec3(-g.x(), -g.y(), 1.0).normalized();
  return {R_WT_ * Vec3(p_T.x(), p_T.y(), h), R_WT_ * n_T};
}

InclinedPlane::InclinedPlane(double slope, const Eigen::Vector2d& uphill, double h0, const Mat3& R_WT)
    : Terrain(R_WT), h0_(h0) {
  if (!(uphill.norm() > 0.0)) throw InputError("inclined plane: the uphill direction must be non-zero");
  if (!(std::abs(slope) < 1.5707963267948966)) throw InputError("inclined plane: |slope| must be below 90 deg");
  grad_ = std::tan(slope) * uphill.normalized();
}

double InclinedPlane::height(double x, double y) const { return h0_ + grad_.dot(Eigen::Vector2d(x, y)); }

StepTerrain::StepTerrain(double step_height, const Eigen::Vector2d& edge_point, const Eigen::Vector2d& towards_step,
                         const Mat3& R_WT)
    : Terrain(R_WT), h_(step_height), p_(edge_point) {
  if (!(towards_step.norm() > 0.0)) throw InputError("step terrain: the direction towards the step must be non-zero");
  d_ = towards_step.normalized();
}

double StepTerrain::distancePastEdge(double x, double y) const { return d_.dot(Eigen::Vector2d(x, y) - p_); }

double StepTerrain::height(double x, double y) const { return distancePastEdge(x, y) >= 0.0 ? h_ : 0.0; }

HeightField::HeightField(double x0, double y0, double dx, double dy, int nx, int ny, std::vector<double> heights,
                         const Mat3& R_WT)
    : Terrain(R_WT), x0_(x0), y0_(y0), dx_(dx), dy_(dy), nx_(nx), ny_(ny), h_(std::move(heights)) {
  if (nx < 2 || ny < 2) throw InputError("height field: needs at least 2 x 2 nodes");
  if (!(dx > 0.0) || !(dy > 0.0)) throw InputError("height field: dx and dy must be positive");
  if (h_.size() != static_cast<std::size_t>(nx) * ny) throw InputError("height field: nx * ny heights expected");
}

void HeightField::cell(double x, double y, int& i, int& j, double& tx, double& ty) const {
  const double u = std::clamp((x - x0_) / dx_, 0.0, static_cast<double>(nx_ - 1));
  const double v = std::clamp((y - y0_) / dy_, 0.0, static_cast<double>(ny_ - 1));
  i = std::min(static_cast<int>(u), nx_ - 2);
  j = std::min(static_cast<int>(v), ny_ - 2);
  tx = u - i;
  ty = v - j;
}

double HeightField::height(double x, double y) const {
  int i, j;
  double tx, ty;
  cell(x, y, i, j, tx, ty);
  return (1 - tx) * (1 - ty) * at(i, j) + tx * (1 - ty) * at(i + 1, j) + (1 - tx) * ty * at(i, j + 1) +
         tx * ty * at(i + 1, j + 1);
}

Eigen::Vector2d HeightField::gradient(double x, double y) const {
  int i, j;
  double tx, ty;
  cell(x, y, i, j, tx, ty);
  // Outside the grid the surface is clamped (flat continuation): zero slope there.
  const bool in_x = x >= x0_ && x <= x0_ + (nx_ - 1) * dx_;
  const bool in_y = y >= y0_ && y <= y0_ + (ny_ - 1) * dy_;
  const double hx = ((1 - ty) * (at(i + 1, j) - at(i, j)) + ty * (at(i + 1, j + 1) - at(i, j + 1))) / dx_;
  const double hy = ((1 - tx) * (at(i, j + 1) - at(i, j)) + tx * (at(i + 1, j + 1) - at(i + 1, j))) / dy_;
  return {in_x ? hx : 0.0, in_y ? hy : 0.0};
}

std::unique_ptr<HeightField> loadHeightField(const std::filesystem::path& path, const Mat3& R_WT) {
  const std::string file = path.string();
  const char* header[] = {"x0_m", "y0_m", "dx_m", "dy_m", "nx", "ny"};
  const std::string text = readTextFile(path);
  std::vector<std::pair<int, std::vector<std::string>>> lines;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    lines.emplace_back(line_no, splitCsvLine(line, file, line_no));
  }
  if (lines.empty()) throw InputError(file, 0, "", "empty height field file");
  const auto& [hline, names] = lines[0];
  if (names.size() != 6) throw InputError(file, hline, "", "expected the header x0_m,y0_m,dx_m,dy_m,nx,ny");
  for (int k = 0; k < 6; ++k) {
    std::string name = names[k];
    name.erase(0, name.find_first_not_of(' '));
    name.erase(name.find_last_not_of(' ') + 1);
    if (name != header[k]) throw InputError(file, hline, name, std::string("expected '") + header[k] + "'");
  }
  if (lines.size() < 2) throw InputError(file, hline, "", "missing the grid parameter row");
  const auto& [pline, params] = lines[1];
  if (params.size() != 6) throw InputError(file, pline, "", "expected 6 grid parameters");
  double p[6];
  for (int k = 0; k < 6; ++k)
    if (!parseNumber(params[k], p[k])) throw InputError(file, pline, header[k], "not a number: '" + params[k] + "'");
  const int nx = static_cast<int>(p[4]), ny = static_cast<int>(p[5]);
  if (nx != p[4] || nx < 2) throw InputError(file, pline, "nx", "must be an integer >= 2");
  if (ny != p[5] || ny < 2) throw InputError(file, pline, "ny", "must be an integer >= 2");
  if (!(p[2] > 0.0)) throw InputError(file, pline, "dx_m", "must be positive");
  if (!(p[3] > 0.0)) throw InputError(file, pline, "dy_m", "must be positive");
  if (static_cast<int>(lines.size()) - 2 != ny)
    throw InputError(file, lines.back().first, "", "expected " + std::to_string(ny) + " rows of heights, found " +
                                                       std::to_string(lines.size() - 2));
  std::vector<double> h;
  h.reserve(static_cast<std::size_t>(nx) * ny);
  for (std::size_t r = 2; r < lines.size(); ++r) {
    const auto& [ln, fields] = lines[r];
    if (static_cast<int>(fields.size()) != nx)
      throw InputError(file, ln, "", "expected " + std::to_string(nx) + " heights, found " + std::to_string(fields.size()));
    for (int k = 0; k < nx; ++k) {
      double v = 0.0;
      if (!parseNumber(fields[k], v))
        throw InputError(file, ln, "height[" + std::to_string(k) + "]", "not a number: '" + fields[k] + "'");
      h.push_back(v);
    }
  }
  return std::make_unique<HeightField>(p[0], p[1], p[2], p[3], nx, ny, std::move(h), R_WT);
}

}  // namespace rover::terrain
