// studies: the index of the predefined studies, with the one-line purpose of
// each and the thesis figure or table it reproduces.
//
//   studies           the table
//   studies --names   the names only, one per line (for scripts)
#include <iostream>
#include <string_view>

#include "rover/studies/StudyRunner.hpp"

int main(int argc, char** argv) {
  const std::string_view arg = argc > 1 ? argv[1] : "";
  if (arg == "--names") {
    for (const auto& s : rover::study::registeredStudies()) std::cout << s->info().name << '\n';
    return 0;
  }
  if (arg == "--help" || arg == "-h") {
    std::cout << "studies: lists the predefined studies.\n  studies          table of name, thesis figure/table "
                 "and purpose\n  studies --names  names only\n";
    return 0;
  }
  if (!arg.empty()) {
    std::cerr << "studies: error: unknown argument '" << arg << "' (see --help)\n";
    return 2;
  }
  std::cout << "Predefined studies (each is an executable in bin/):\n\n";
  rover::study::printIndex(std::cout);
  return 0;
}
