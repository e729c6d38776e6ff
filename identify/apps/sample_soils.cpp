// sample_soils: soil files drawn from the confidence region of an
// identification (issue 17, item 2; method: identify/include/rover/identify/
// SoilSampler.hpp).
//
//   sample_soils --fit results/identify_soil [--samples 64] [--seed 1]
//                [--covariance-scale 1] [--bound NAME:LO:HI ...] --out DIR
//
// Writes DIR/sample_0000.toml ... (every tool reads them) and DIR/samples.csv
// (sample, one column per sampled parameter in SI). Exit 0, 2 bad input
// (missing or malformed fit.json / soil.toml, no covariance matrix, confounded
// parameters, bad options), 1 when the truncation accepts almost nothing.
#include <CLI/CLI.hpp>
#include <iostream>
#include <sstream>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/CommandLine.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/core/Main.hpp"
#include "rover/identify/SoilSampler.hpp"

using namespace rover;
using namespace rover::ident;

int main(int argc, char** argv) {
  return runMain("sample_soils", [&]() -> int {
    CLI::App app{"Soil files sampled from an identification's confidence region (multivariate normal of fit.json's "
                 "covariance, truncated to the bounds, Latin hypercube in the principal axes, seeded)",
                 "sample_soils"};
    std::string fit, out_dir;
    std::vector<std::string> bound_texts;
    long long samples = 64;
    SamplerOptions o;
    bool quiet = false;
    app.add_option("--fit", fit, "identify_soil's output directory or its fit.json (soil.toml beside it)")->required();
    app.add_option("--out", out_dir, "output directory")->required();
    app.add_option("--samples", samples, "number of soils, 1-1e6 (default 64)");
    app.add_option("--seed", o.seed, "seed (default 1)");
    app.add_option("--covariance-scale", o.covariance_scale, "factor on the covariance (default 1)");
    app.add_option("--bound", bound_texts, "truncation NAME:LO:HI in SI (default: the fit's bounds); repeatable");
    app.add_flag("--quiet", quiet, "print nothing on success");
    if (auto status = parseCommandLine(app, argc, argv)) return *status;
    if (samples < 1 || samples > 1000000) throw InputError("--samples: must be in [1, 1e6], got " + std::to_string(samples));
    o.samples = static_cast<std::size_t>(samples);
    checkRange("--covariance-scale", o.covariance_scale, 1e-6, 1e4, "");
    for (const auto& b : bound_texts) o.bounds.push_back(parseBound(b, "--bound"));
    const std::filesystem::path out(out_dir);
    checkOutputDirectory("--out", out, {"samples.csv"});
    const SoilUncertainty u = readSoilUncertainty(fit);
    const SoilSamples s = sampleSoils(u, o);
    std::ostringstream csv;
    std::vector<std::string> header{"sample"};
    for (auto q : s.parameters) header.emplace_back(parameterName(q));
    writeCsvRow(csv, header);
    for (std::size_t k = 0; k < s.values.size(); ++k) {
      std::vector<std::string> row{std::to_string(k)};
      for (Eigen::Index j = 0; j < s.values[k].size(); ++j) row.push_back(formatNumber(s.values[k][j]));
      writeCsvRow(csv, row);
    }
    writeSampleSoils(out, s, u, o);
    writeFileAtomic(out / "samples.csv", csv.str());
    if (!quiet)
      std::cout << "sample_soils: " << s.values.size() << " soils in " << out.string() << " (" << s.batches
                << " Latin-hypercube batch(es), " << s.rejected << " points outside the bounds dropped)\n";
    return 0;
  });
}
