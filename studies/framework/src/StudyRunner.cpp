#include "rover/studies/StudyRunner.hpp"

#include <nlohmann/json.hpp>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <optional>
#include <regex>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/CommandLine.hpp"
#include "rover/core/Error.hpp"
#include "rover/core/JsonFile.hpp"
#include "rover/core/Provenance.hpp"
#include "rover/optimize/sweep/RunLock.hpp"

namespace rover::study {

bool mpiRunnerBuilt() {
#if defined(ROVER_STUDIES_HAVE_MPI) && ROVER_STUDIES_HAVE_MPI
  return true;
#else
  return false;
#endif
}

namespace {

struct CommandLine {
  std::string out;
  int threads = 0;
  std::vector<std::string> sets;
  std::string config;
  std::string shard;
  bool list_params = false, resume = false, quiet = false, merge = false;
  std::vector<std::string> argv;
};

/// Parses the common flags. Returns nullopt when --help was printed.
std::optional<CommandLine> parseCommandLine(const StudyInfo& info, int argc, const char* const* argv, bool print) {
  CommandLine cl;
  for (int k = 0; k < argc; ++k) cl.argv.emplace_back(argv[k]);
  CLI::App app{info.purpose + (info.reproduces.empty() || info.reproduces == "-" ? std::string()
                                                                                 : " (thesis " + info.reproduces + ")"),
               info.name};
  app.add_option("--out", cl.out, "output directory (default results/" + info.name + ")")->type_name("DIR");
  app.add_option("--threads", cl.threads, "OpenMP threads per process (default: all cores)")->type_name("N");
  app.add_option("--set", cl.sets, "override a parameter (repeatable; see --list-params)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  app.add_option("--config", cl.config, "TOML file of parameter values (key = value, same names as --set)")
      ->type_name("FILE");
  app.add_option("--shard", cl.shard, "evaluate only the points with id % M == K (0 <= K < M)")->type_name("K/M");
  app.add_flag("--merge", cl.merge, "merge the shard files in --out into results.csv, meta.json and plots");
  app.add_flag("--resume", cl.resume, "skip the points already in the journal of --out");
  app.add_flag("--quiet", cl.quiet, "no progress or summary on stderr");
  app.add_flag("--list-params", cl.list_params, "print every parameter with its default, unit and meaning");
  app.footer(
      "Writes DIR/results.csv, DIR/meta.json and the plots; exit status 0 (all points ok), 1 (some points "
      "failed), 2 (bad input, nothing written).");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    if (print) std::cout << app.help();
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    throw InputError(std::string(e.what()) + " (see --help)");
  }
  if (cl.out.empty()) cl.out = "results/" + info.name;
  if (app.count("--threads") && (cl.threads < 1 || cl.threads > opt::kMaxThreads))
    throw InputError("--threads: " + std::to_string(cl.threads) + " is out of range [1, " +
                     std::to_string(opt::kMaxThreads) + "]");
  if (cl.merge && (!cl.sets.empty() || !cl.config.empty() || !cl.shard.empty() || cl.resume))
    throw InputError(
        "--merge takes the parameters from the shard files: it cannot be combined with --set, "
        "--config, --shard or --resume");
  return cl;
}

std::string hexHash(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

/// The parameters of `study` with the framework's own (`seed`). Every numeric
/// parameter must declare a plausible range (a rover::Error otherwise: a
/// programming error of the study, found by its first run).
Parameters declareParameters(const Study& study) {
  Parameters p;
  study.declare(p);
  if (!p.has("seed"))
    p.addInteger("seed", 1, "-", "study seed; the seed of point id is splitmix64(splitmix64(seed) ^ id)")
        .atLeast(0)
        .atMost(9223372036854775807.0);
  for (const auto& s : p.specs())
    if (s.numeric() && !s.bounded())
      throw Error(study.info().name + ": parameter '" + s.name() +
                  "' declares no plausible range (give it both atLeast/above and atMost/below)");
  return p;
}

/// Everything the run needs, validated (phase 1).
struct Prepared {
  Parameters params;
  Plan plan;
  std::optional<opt::ResultLayout> layout;
  opt::Shard shard;
  std::filesystem::path dir;
  std::string stem;  // "results" or "shard-K-of-M"
  std::string context;
  nlohmann::ordered_json inputs;
  nlohmann::json provenance;  // taken when the run starts
};

/// The files a run writes into its directory (checked before anything is
/// computed: none may be a directory), the longest name included.
std::vector<std::string> outputFiles(const std::string& stem, bool merge) {
  std::vector<std::string> files{"run.lock", stem + ".csv", stem == "results" ? "meta.json" : stem + ".meta.json"};
  if (!merge) {
    files.push_back(stem + ".journal.csv");
    files.push_back(stem + ".journal.rank" + std::to_string(opt::kMaxThreads) + ".csv");
  }
  if (stem != "results") files.push_back(stem + ".lock");
  return files;
}

/// The output directory of a run on rank 0: created when missing, locked
/// from validation to the last file (opt::RunLock). On bad input (exit 2)
/// abandon() leaves the file system as it was: the lock file goes, and so do
/// the directories this run created (when still empty).
class OutputDirectory {
 public:
  void open(const std::filesystem::path& dir, const std::string& part, const std::string& description) {
    namespace fs = std::filesystem;
    std::error_code ec;
    std::vector<fs::path> missing;
    for (fs::path d = dir; !d.empty() && !fs::exists(d, ec); d = d.parent_path()) {
      missing.push_back(d);
      if (d == d.parent_path()) break;
    }
    for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
      const bool made = fs::create_directory(*it, ec);
      if (ec) {
        abandon();
        throw InputError("--out " + dir.string() + ": cannot create " + it->string() + ": " + ec.message());
      }
      if (made) created_.push_back(*it);  // not one another run created meanwhile
    }
    try {
      lock_ = std::make_unique<opt::RunLock>(dir, part, description);
    } catch (...) {
      abandon();
      throw;
    }
  }
  const std::string& takenOver() const {
    static const std::string none;
    return lock_ ? lock_->takenOver() : none;
  }
  void abandon() {
    lock_.reset();
    std::error_code ec;
    for (auto it = created_.rbegin(); it != created_.rend(); ++it) std::filesystem::remove(*it, ec);  // only if empty
    created_.clear();
  }
  void close() {
    lock_.reset();
    created_.clear();
  }

 private:
  std::vector<std::filesystem::path> created_;
  std::unique_ptr<opt::RunLock> lock_;
};

/// "a whole run (results.journal.csv)" or "shard 1/4 (shard-1-of-4.journal.csv)".
std::string describeJournal(const std::string& file) {
  std::smatch m;
  static const std::regex shard(R"(shard-(\d+)-of-(\d+)\..*)");
  if (std::regex_match(file, m, shard)) return "shard " + m[1].str() + "/" + m[2].str() + " (" + file + ")";
  return "a whole run (" + file + ")";
}

/// --resume must find the journal of what it was asked to resume: a
/// whole-run journal does not resume a shard, nor the reverse (the journals
/// are different files, so this would otherwise silently start afresh).
/// Returns a note when there is nothing to resume.
std::string checkResume(const std::filesystem::path& dir, const std::string& stem, const opt::Shard& shard) {
  const std::filesystem::path journal = dir / (stem + ".journal.csv");
  if (!opt::journalFiles(journal).empty()) return {};  // its fingerprint is checked when it is read
  static const std::regex journals(R"((results|shard-\d+-of-\d+)\.journal(\.rank\d+)?\.csv)");
  std::vector<std::string> others;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, journals)) others.push_back(name);
  }
  std::sort(others.begin(), others.end());
  const std::string wanted = shard.whole() ? "a whole run" : "shard " + shard.str();
  if (!others.empty())
    throw InputError("--resume: " + dir.string() + " holds the journal of " + describeJournal(others.front()) +
                     ", not of " + wanted + "; resume with the --shard of the interrupted run (or none for a whole "
                     "run), or run without --resume to start afresh");
  return "nothing to resume in " + dir.string() + " (no journal of " + wanted + "); starting afresh";
}

/// Builds the plan and records the inputs (with their hashes, which also go
/// into the fingerprint: a changed soil file invalidates a journal).
void plan(const Study& study, Prepared& p) {
  detail::setRunJournal(p.dir / (p.stem + ".journal.csv"));
  p.plan = study.plan(p.params);
  if (!p.plan.evaluate) throw Error(study.info().name + ": plan() returned no evaluation");
  p.layout.emplace(p.plan.sweep.names(), p.plan.outputs);
  p.context = study.info().name + "\n" + p.params.canonical();
  nlohmann::ordered_json files = nlohmann::ordered_json::array();
  for (const auto& f : p.plan.inputs) {
    const std::string text = readTextFile(f);
    const std::string hash = hexHash(opt::fnv1a64(text));
    files.push_back({{"path", f.string()}, {"bytes", text.size()}, {"fnv1a64", hash}});
    p.context += "input " + f.string() + " " + hash + "\n";
  }
  p.inputs["files"] = files;
}

std::string firstFailure(const std::vector<opt::PointResult>& rows, std::size_t error_column) {
  for (const auto& r : rows)
    if (r.failed) {
      std::string_view line(r.row);
      if (!line.empty() && line.back() == '\n') line.remove_suffix(1);
      const auto fields = splitCsvLine(line, "", 0);
      return "id " + std::to_string(r.id) + ": " + (error_column < fields.size() ? fields[error_column] : "?");
    }
  return {};
}

/// Reads results.csv back and lets the study draw its plots. Returns their names.
std::vector<std::string> report(const Study& study, const Prepared& p, bool quiet) {
  const CsvTable table = CsvTable::read(p.dir / "results.csv");
  const bool gnuplot = !gnuplotProgram().empty();
  Report r(p.params, table, p.dir, gnuplot, quiet);
  study.report(r);
  r.drawPlots();  // one gnuplot process for all of the study's figures
  if (!gnuplot && !r.plots().empty())
    std::cerr << study.info().name << ": warning: gnuplot not found; wrote the plot data and scripts (.dat, .gp) "
              << "but no images (apt-get install gnuplot-nox)\n";
  return r.plots();
}

nlohmann::ordered_json baseMeta(const Study& study, const Prepared& p) {
  const StudyInfo info = study.info();
  nlohmann::ordered_json m;
  m["study"] = info.name;
  m["purpose"] = info.purpose;
  m["reproduces"] = info.reproduces;
  m["provenance"] = p.provenance;
  m["inputs"] = p.inputs;
  m["parameters"] = p.params.toJson();
  // Units and meanings beside the values, so that a report drawn from the
  // result files alone (StudyReport.hpp) can show them.
  nlohmann::ordered_json param_info = nlohmann::ordered_json::object();
  for (const auto& spec : p.params.specs())
    param_info[spec.name()] = {{"unit", spec.unit()}, {"meaning", spec.meaning()}, {"origin", spec.origin()}};
  m["parameter_info"] = param_info;
  m["columns"] = p.layout->columns();
  m["points"] = p.plan.sweep.size();
  return m;
}

int runMerge(const Study& study, Prepared& p, const CommandLine& cl) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string name = study.info().name;
  // Shard metadata: DIR/shard-K-of-M.meta.json.
  const std::regex pattern(R"(shard-(\d+)-of-(\d+)\.meta\.json)");
  std::vector<std::pair<opt::Shard, std::filesystem::path>> metas;
  std::error_code ec;
  if (std::filesystem::is_directory(p.dir, ec))
    for (const auto& e : std::filesystem::directory_iterator(p.dir)) {
      std::smatch m;
      const std::string fname = e.path().filename().string();
      if (std::regex_match(fname, m, pattern))
        metas.push_back({opt::Shard{std::stoul(m[1]), std::stoul(m[2])}, e.path()});
    }
  if (metas.empty())
    throw InputError(p.dir.string() + ": no shard-K-of-M.meta.json to merge (run the shards with --shard K/M --out " +
                     p.dir.string() + " first, or copy their files there)");
  std::sort(metas.begin(), metas.end(), [](const auto& a, const auto& b) { return a.first.index < b.first.index; });

  std::string fingerprint;
  std::vector<opt::ShardFile> files;
  nlohmann::ordered_json shards = nlohmann::ordered_json::array();
  nlohmann::json first_params;
  std::size_t evaluated = 0;
  for (const auto& [shard, path] : metas) {
    const nlohmann::json m = readJsonFile(path);
    if (!m.is_object()) throw InputError(path.string(), 1, "", "not a JSON object (a shard's meta.json)");
    if (!m.contains("parameters") || !m["parameters"].is_object())
      throw InputError(path.string(), 0, "parameters", "missing or not an object");
    if (m.value("study", "") != name)
      throw InputError(path.string(), 0, "study", "written by study '" + m.value("study", "") + "', not " + name);
    const std::string fp = m.value("fingerprint", "");
    if (fingerprint.empty()) {
      fingerprint = fp;
      first_params = m.at("parameters");
    } else if (fp != fingerprint) {
      throw InputError(path.string(), 0, "fingerprint",
                       "shard of a different sweep (fingerprint " + fp + ", not " + fingerprint + ")");
    }
    evaluated += m.value("evaluated_points", std::size_t{0});
    shards.push_back({{"shard", shard.str()},
                      {"meta", path.filename().string()},
                      {"host", m["provenance"].value("host", "")},
                      {"threads", m.value("threads", 0)},
                      {"wall_time_s", m.value("wall_time_s", 0.0)}});
    files.push_back(
        {shard, p.dir / ("shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".csv")});
  }
  p.params.fromJson(first_params, metas.front().second.string());
  p.params.validate();
  plan(study, p);
  const std::string expected =
      opt::sweepFingerprint(p.plan.sweep, *p.layout, static_cast<std::uint64_t>(p.params.integer("seed")), p.context);
  if (expected != fingerprint)
    throw InputError(metas.front().second.string(), 0, "fingerprint",
                     "the shards were computed from other inputs or another version of the study (fingerprint " +
                         fingerprint + ", now " + expected + "); re-run the shards");
  opt::MergedResults merged = opt::mergeShardFiles(files, p.plan.sweep.size());
  if (merged.header != p.layout->header())
    throw InputError(files.front().path.string(), 1, "", "header is not the study's results header");
  const std::size_t failed = merged.failed;
  const std::string first = firstFailure(merged.rows, p.layout->columnCount() - 2);
  opt::writeResultFile(p.dir / "results.csv", merged.header, std::move(merged.rows));
  const auto plots = report(study, p, cl.quiet);

  nlohmann::ordered_json meta = baseMeta(study, p);
  meta["fingerprint"] = fingerprint;
  meta["merged_from"] = shards;
  meta["shard"] = nullptr;
  meta["evaluated_points"] = evaluated;
  meta["failed_points"] = failed;
  meta["plots"] = plots;
  meta["results"] = "results.csv";
  meta["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  writeFileAtomic(p.dir / "meta.json", meta.dump(2) + "\n");
  if (!cl.quiet) {
    std::cerr << name << ": merged " << files.size() << " shards, " << p.plan.sweep.size() << " points, " << failed
              << " failed; results in " << p.dir.string() << '\n';
    if (failed) std::cerr << name << ": first failed point: " << first << '\n';
  }
  return failed > 0 ? 1 : 0;
}

/// Prints `e` (rank 0) and returns its exit status.
int reportError(const std::string& program, const std::exception& e) {
  std::cerr << program << ": error: " << e.what() << '\n';
  return exitStatusFor(e);
}

}  // namespace

int runStudy(const Study& study, int argc, const char* const* argv, opt::ProcessGroup* group) {
  const auto t0 = std::chrono::steady_clock::now();
  opt::ProcessGroup single;
  opt::ProcessGroup& g = group ? *group : single;
  const bool root = g.rank() == 0;
  const StudyInfo info = study.info();

  // Phase 1: everything that can be wrong with the input, before anything is
  // computed. Every rank validates; they agree on the outcome. Rank 0 takes
  // the lock of the output directory as soon as the command line and the
  // parameters are valid, and holds it to the last file; on bad input it
  // undoes even that (exit 2 writes nothing).
  std::optional<CommandLine> cl;
  Prepared p;
  OutputDirectory out;
  int status = 0, threads = 1;
  std::string error;
  std::vector<std::string> notes;  // printed once phase 1 has succeeded (exit 2 prints one line only)
  try {
    cl = parseCommandLine(info, argc, argv, root);
    if (cl) {
      p.params = declareParameters(study);
      p.provenance = provenance();
      p.inputs["command_line"] = cl->argv;
      p.dir = cl->out;
      if (!cl->merge) {
        if (!cl->config.empty()) p.params.loadConfig(cl->config);
        for (const auto& s : cl->sets) p.params.set(s);
        p.params.validate();
        if (!cl->shard.empty()) p.shard = opt::parseShard(cl->shard);
        p.inputs["config"] = cl->config.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(cl->config);
        p.inputs["set"] = cl->sets;
      }
      p.stem = p.shard.whole() ? std::string("results")
                               : "shard-" + std::to_string(p.shard.index) + "-of-" + std::to_string(p.shard.count);
      if (!cl->list_params) {
        checkOutputDirectory("--out", p.dir, outputFiles(p.stem, cl->merge));
        // More threads than processors only slows a CPU-bound sweep (and
        // 10^5 of them crash libgomp): cap to what this process may run on.
        const int available = opt::availableProcessors();
        const int requested = cl->threads > 0 ? cl->threads : opt::defaultThreads();
        threads = std::clamp(requested, 1, available);
        if (requested > available)
          notes.push_back((cl->threads > 0 ? "--threads " + std::to_string(requested)
                                           : "OpenMP default of " + std::to_string(requested) + " threads") +
                          ": this process can run on " + std::to_string(available) + " processors; using " +
                          std::to_string(threads));
        if (root)
          out.open(p.dir, p.shard.whole() ? "" : p.stem,
                   info.name + (cl->merge ? " --merge" : p.shard.whole() ? "" : " shard " + p.shard.str()));
        if (root && !out.takenOver().empty())
          notes.push_back("took over the lock of " + p.dir.string() + " from a run that ended without releasing it: " +
                          out.takenOver());
        if (!cl->merge) {
          plan(study, p);
          if (root && cl->resume)
            if (std::string note = checkResume(p.dir, p.stem, p.shard); !note.empty()) notes.push_back(note);
        }
      }
    }
  } catch (const std::exception& e) {
    status = exitStatusFor(e);
    error = e.what();
  }
  if (g.size() > 1) {
    const int worst = g.maxOverRanks(status);
    const bool root_failed = g.broadcast(status ? "1" : "0") == "1";
    if (status && (root || !root_failed)) std::cerr << info.name << ": error: " << error << '\n';
    if (worst) {
      if (root) out.abandon();
      return worst;
    }
  } else if (status) {
    out.abandon();
    std::cerr << info.name << ": error: " << error << '\n';
    return status;
  }
  if (!cl) return 0;  // --help
  if (cl->list_params) {
    if (root) {
      std::cout << info.name << ": " << info.purpose << "\n\n";
      p.params.printList(std::cout);
    }
    return 0;
  }
  if (root && !cl->quiet)
    for (const auto& n : notes) std::cerr << info.name << ": note: " << n << '\n';
  // Exit 2 (bad input found late: a journal of another sweep) leaves the
  // directory as found; anything else keeps what was written.
  auto finish = [&](int code) {
    if (root) {
      if (code == 2)
        out.abandon();
      else
        out.close();
    }
    return code;
  };
  if (cl->merge) {
    if (root) {
      try {
        status = runMerge(study, p, *cl);
      } catch (const std::exception& e) {
        status = reportError(info.name, e);
      }
    }
    return finish(g.size() > 1 ? std::stoi(g.broadcast(std::to_string(status))) : status);
  }

  // Phase 2: the sweep.
  const std::filesystem::path journal = p.dir / (p.stem + ".journal.csv");
  opt::SweepRunOptions o;
  o.seed = static_cast<std::uint64_t>(p.params.integer("seed"));
  o.threads = threads;
  o.shard = p.shard;
  o.journal = journal;
  o.resume = cl->resume;
  o.context = p.context;
  o.progress.enabled = !cl->quiet;
  o.progress.label = info.name + (p.shard.whole() ? "" : " shard " + p.shard.str());
  if (const char* env = std::getenv("ROVER_PROGRESS_SECONDS")) {
    double seconds = 0;
    if (parseNumber(env, seconds) && seconds >= 0) o.progress.interval_s = seconds;
  }
  o.group = &g;
  if (root && !cl->resume && !cl->quiet && !opt::journalFiles(journal).empty())
    std::cerr << info.name << ": note: starting afresh in " << p.dir.string()
              << " (use --resume to continue the previous run)\n";
  opt::SweepRun run;
  try {
    run = opt::runSweep(p.plan.sweep, *p.layout, p.plan.evaluate, o);
  } catch (const std::exception& e) {
    // runSweep shares phase-1 failures with every rank; only rank 0 reports.
    if (root) reportError(info.name, e);
    return finish(exitStatusFor(e));
  }

  // Phase 3, rank 0: results, plots, meta.json; then the lock goes.
  if (root) {
    try {
      const std::string first = firstFailure(run.results, p.layout->columnCount() - 2);
      opt::writeResultFile(p.dir / (p.stem + ".csv"), p.layout->header(), std::move(run.results));
      std::vector<std::string> plots;
      if (p.shard.whole()) plots = report(study, p, cl->quiet);
      nlohmann::ordered_json meta = baseMeta(study, p);
      meta["fingerprint"] = run.fingerprint;
      meta["shard"] = p.shard.whole() ? nlohmann::ordered_json(nullptr)
                                      : nlohmann::ordered_json{{"index", p.shard.index}, {"count", p.shard.count}};
      meta["shard_points"] = run.points;
      meta["evaluated_points"] = run.evaluated;
      meta["resumed_points"] = run.resumed;
      meta["failed_points"] = run.failed;
      meta["threads"] = run.threads;
      meta["mpi_ranks"] = g.size();
      meta["results"] = p.stem + ".csv";
      meta["plots"] = plots;
      meta["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      writeFileAtomic(p.dir / (p.shard.whole() ? std::string("meta.json") : p.stem + ".meta.json"),
                      meta.dump(2) + "\n");
      if (!cl->quiet) {
        std::cerr << o.progress.label << ": " << run.points << " points (" << run.resumed << " resumed, "
                  << run.evaluated << " evaluated), " << run.failed << " failed, " << opt::formatDuration(run.wall_s)
                  << " on " << g.size() * run.threads << " threads; wrote " << (p.dir / (p.stem + ".csv")).string()
                  << '\n';
        if (run.failed) std::cerr << info.name << ": first failed point: " << first << '\n';
      }
      status = run.failed > 0 ? 1 : 0;
    } catch (const std::exception& e) {
      status = reportError(info.name, e);
    }
    out.close();
  }
  return g.size() > 1 ? std::stoi(g.broadcast(std::to_string(status))) : status;
}

int studyMain(int argc, char** argv) {
  const auto& studies = registeredStudies();
  if (studies.size() != 1) {
    std::cerr << (argc > 0 ? argv[0] : "study") << ": error: " << studies.size()
              << " studies linked into this executable; a study executable holds exactly one\n";
    return 1;
  }
  return runStudy(*studies.front(), argc, argv);
}

void printIndex(std::ostream& out) {
  std::vector<StudyInfo> infos;
  for (const auto& s : registeredStudies()) infos.push_back(s->info());
  std::sort(infos.begin(), infos.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  std::size_t wn = 5, wr = 10;
  for (const auto& i : infos) {
    wn = std::max(wn, i.name.size());
    wr = std::max(wr, i.reproduces.size());
  }
  out << std::left << std::setw(static_cast<int>(wn)) << "study"
      << "  " << std::setw(static_cast<int>(wr)) << "reproduces"
      << "  purpose\n";
  for (const auto& i : infos)
    out << std::left << std::setw(static_cast<int>(wn)) << i.name << "  " << std::setw(static_cast<int>(wr))
        << i.reproduces << "  " << i.purpose << '\n';
  out << "\nRun one: <study> --help; its parameters: <study> --list-params.\n";
}

}  // namespace rover::study
