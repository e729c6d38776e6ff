// studies: the predefined studies in one multi-call executable, and their
// index (the one-line purpose of each and the thesis figure or table it
// reproduces). bin/<study> is a symbolic link to this executable
// (studies/CMakeLists.txt: the studies compile as unity batches, so they are
// linked once, here); run under a study's name, it runs that study.
//
//   <study> ...       the study (bin/<study>, a link to this executable)
//   studies <study> ...
//                     the same
//   studies           the table
//   studies --names   the names only, one per line (for scripts)
//   studies report [RESULTS_DIR]
//                     RESULTS_DIR/index.html and a report.html per study folder
//                     (default results/), from the result files alone
#include <filesystem>
#include <iostream>
#include <string>
#include <string_view>

#include "rover/core/Error.hpp"
#include "rover/studies/StudyReport.hpp"
#include "rover/studies/StudyRunner.hpp"

int main(int argc, char** argv) {
  const std::string self = argc > 0 ? std::filesystem::path(argv[0]).filename().string() : "";
  if (const auto* study = rover::study::findStudy(self)) return rover::study::runStudy(*study, argc, argv);
  const std::string_view arg = argc > 1 ? argv[1] : "";
  if (const auto* study = rover::study::findStudy(arg)) return rover::study::runStudy(*study, argc - 1, argv + 1);
  if (arg == "--names") {
    for (const auto& s : rover::study::registeredStudies()) std::cout << s->info().name << '\n';
    return 0;
  }
  if (arg == "--help" || arg == "-h") {
    std::cout << "studies: the predefined studies.\n  studies          table of name, thesis figure/table "
                 "and purpose\n  studies --names  names only\n  studies <study> ...\n"
                 "                   runs the study (as bin/<study> does)\n  studies report [RESULTS_DIR]\n"
                 "                   writes RESULTS_DIR/index.html and RESULTS_DIR/<study>/report.html "
                 "(default: results)\n";
    return 0;
  }
  if (arg == "report") {
    if (argc > 3) {
      std::cerr << "studies: error: report takes one results folder, got " << argc - 2 << " arguments\n";
      return 2;
    }
    try {
      const auto pages = rover::study::writeResultsReport(argc > 2 ? argv[2] : "results");
      std::cout << "report: " << pages.front().string() << " (" << pages.size() - 1 << " study pages)\n";
      return 0;
    } catch (const rover::InputError& e) {
      std::cerr << "studies: error: " << e.what() << '\n';
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "studies: error: " << e.what() << '\n';
      return 1;
    }
  }
  if (!arg.empty()) {
    std::cerr << "studies: error: unknown argument or study '" << arg << "' (see --help)\n";
    return 2;
  }
  std::cout << "Predefined studies (each runs as bin/<study>):\n\n";
  rover::study::printIndex(std::cout);
  return 0;
}
