#include "app/task/io.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/task/yaml_file.h"
#include "base/atomic_file.h"

namespace agrl::app {

std::string ReadFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError("cannot read " + path + ": it is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read " + path + ": " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void CheckWritable(const std::string& path) {
  namespace fs = std::filesystem;
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw InputError("cannot write " + path + ": it is a directory, expected a file name");
  if (!fs::is_directory(dir, ec))
    throw InputError("cannot write " + path + ": directory " + dir.string() + " does not exist");
  if (access(dir.c_str(), W_OK) != 0)
    throw InputError("cannot write " + path + ": directory " + dir.string() + " is not writable");
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  CheckWritable(path);
  try {
    base::WriteFileBytes(path, content.data(), content.size());
  } catch (const base::WriteError& e) {
    throw InputError(e.what());
  }
}

namespace {

std::string Where(const std::string& path, const YAML::Mark& m) {
  return path + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

}  // namespace

std::string YamlWhere(const std::string& path, const YAML::Mark& m) { return Where(path, m); }

YAML::Node ReadYaml(const std::string& path) {
  std::string text = ReadFile(path);  // a missing file or a directory, named as such
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(Where(path, e.mark) + ": error: " + e.msg);
  }
}

void LoadPredicates(const std::string& path, fsa::PredicateTable* table) {
  std::string text = ReadFile(path);
  YAML::Node root = ReadYaml(path);
  if (!root.IsMap() || !root["predicates"])
    throw InputError(path +
                     ": error: expected a mapping with a 'predicates' key, e.g. "
                     "predicates: {red: \"dist_red < 0.05\"}");
  YAML::Node preds = root["predicates"];
  if (!preds.IsMap())
    throw InputError(Where(path, preds.Mark()) +
                     ": error: 'predicates' must map names to comparisons, e.g. red: \"dist_red "
                     "< 0.05\"");
  std::vector<std::string> lines;
  {
    std::istringstream ss(text);
    for (std::string l; std::getline(ss, l);) lines.push_back(l);
  }
  std::string errors;
  for (const auto& kv : preds) {
    const YAML::Node& key = kv.first;
    const YAML::Node& value = kv.second;
    if (!key.IsScalar())
      throw InputError(Where(path, key.Mark()) + ": error: a predicate name must be a plain word");
    if (!value.IsScalar())
      throw InputError(Where(path, value.Mark()) + ": error: predicate '" + key.Scalar() +
                       "' must be a comparison written as a string, e.g. \"dist_red < 0.05\"");
    fsa::Source src;
    src.name = path;
    src.text = value.Scalar();
    src.base_line = value.Mark().line + 1;
    src.base_column = value.Mark().column + 1;
    // A quoted scalar's mark is its opening quote; the text starts after it.
    size_t line = static_cast<size_t>(value.Mark().line);
    size_t col = static_cast<size_t>(value.Mark().column);
    if (line < lines.size() && col < lines[line].size() &&
        (lines[line][col] == '"' || lines[line][col] == '\''))
      ++src.base_column;
    std::vector<fsa::Diagnostic> diags = table->Define(key.Scalar(), std::move(src));
    if (!diags.empty()) errors += fsa::FormatDiagnostics(fsa::Source{}, diags);
  }
  if (!errors.empty()) {
    if (errors.back() == '\n') errors.pop_back();
    throw InputError(errors);
  }
}

fsa::Trace LoadTraceCsv(const std::string& path) {
  std::string text = ReadFile(path);
  // A UTF-8 byte order mark (spreadsheets write one) is not part of the first name.
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  std::istringstream ss(text);
  std::string line;
  int lineno = 0;
  auto split = [](std::string_view l) {
    std::vector<std::string_view> fields;
    size_t start = 0;
    while (true) {
      size_t comma = l.find(',', start);
      fields.push_back(
          Trim(l.substr(start, comma == std::string_view::npos ? l.npos : comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    return fields;
  };
  while (std::getline(ss, line)) {
    ++lineno;
    std::string_view l = Trim(line);
    if (l.empty() || l.front() == '#') continue;
    std::vector<std::string_view> fields = split(l);
    if (names.empty()) {
      for (size_t i = 0; i < fields.size(); ++i) {
        std::string_view f = fields[i];
        if (f.empty())
          throw InputError(path + ":" + std::to_string(lineno) + ": error: header field " +
                           std::to_string(i + 1) + " is empty; expected a feature name");
        for (const auto& n : names)
          if (n == f)
            throw InputError(path + ":" + std::to_string(lineno) + ": error: feature '" +
                             std::string(f) + "' appears twice in the header");
        names.emplace_back(f);
      }
      continue;
    }
    if (fields.size() != names.size())
      throw InputError(path + ":" + std::to_string(lineno) + ": error: expected " +
                       std::to_string(names.size()) + " fields (one per header name), found " +
                       std::to_string(fields.size()));
    std::vector<double> row(fields.size());
    for (size_t i = 0; i < fields.size(); ++i) {
      std::string_view f = fields[i];
      double v = 0;
      auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
      if (f.empty() || ec != std::errc() || ptr != f.data() + f.size() || std::isnan(v))
        throw InputError(path + ":" + std::to_string(lineno) + ": error: field " +
                         std::to_string(i + 1) + " ('" + names[i] + "') is '" + std::string(f) +
                         "', expected a number");
      row[i] = v;
    }
    rows.push_back(std::move(row));
  }
  if (names.empty())
    throw InputError(path + ": error: the file is empty; expected a header line of feature names");
  if (rows.empty())
    throw InputError(path + ": error: no data rows; a trace has at least one state");
  Eigen::MatrixXd values(static_cast<Eigen::Index>(rows.size()),
                         static_cast<Eigen::Index>(names.size()));
  for (size_t t = 0; t < rows.size(); ++t)
    for (size_t i = 0; i < names.size(); ++i) values(t, i) = rows[t][i];
  return fsa::Trace(std::move(names), std::move(values));
}

}  // namespace agrl::app
