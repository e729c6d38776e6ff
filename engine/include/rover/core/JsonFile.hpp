#pragma once
/// \file JsonFile.hpp
/// Reading a JSON file the tools wrote (meta.json, summary.json, fit.json)
/// with the house's error form: a parse error is an InputError naming the
/// file and the line of the offending byte, so a hand-edited or truncated
/// file is located at once.

#include <filesystem>
#include <nlohmann/json.hpp>

namespace rover {

/// The parsed document. InputError(file, line, "", "not valid JSON: ...")
/// on a syntax error; InputError naming the file when it cannot be read
/// (readTextFile).
nlohmann::json readJsonFile(const std::filesystem::path& path);

}  // namespace rover
