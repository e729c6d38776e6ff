// chapter4_table: the README's "Chapter 4 reproduced" table (Markdown) from
// every <results>/<study>/thesis_comparison.csv (Chapter4Table.hpp).
//
//   chapter4_table [RESULTS_DIR]   default: results
// Exit 2 (one line on stderr, nothing on stdout) for a missing directory, a
// directory without any thesis_comparison.csv, or a malformed file.
#include <iostream>
#include <string_view>

#include "rover/core/Main.hpp"
#include "rover/studies/Chapter4Table.hpp"

int main(int argc, char** argv) {
  return rover::runMain("chapter4_table", [&] {
    const std::string_view arg = argc > 1 ? argv[1] : "results";
    if (arg == "--help" || arg == "-h") {
      std::cout << "chapter4_table [RESULTS_DIR]: prints the Markdown table of every "
                   "RESULTS_DIR/<study>/thesis_comparison.csv (default RESULTS_DIR: results)\n";
      return 0;
    }
    if (argc > 2) throw rover::InputError("one argument at most: the results directory (see --help)");
    const std::string table = rover::study::chapter4Table(rover::study::readChapter4Results(std::string(arg)));
    std::cout << table;
    return 0;
  });
}
