#include "app/task/io.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/task/internal/yaml.h"
#include "base/atomic_file.h"
#include "base/printable.h"
#include "base/read_file.h"

namespace agrl::task {

std::string ReadFile(const std::string& path, size_t max_bytes) {
  std::string text;
  int err = 0;
  const std::string why = base::ReadRegularFile(path, &text, max_bytes, &err);
  if (!why.empty()) throw InputError(why, err);
  return text;
}

void TakeOutputLock(const std::string& lock_path, const std::string& what) {
  std::string why;
  const int fd = base::OpenLockFile(lock_path, &why);
  if (fd < 0) throw InputError("error: " + why);
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = "";
    ssize_t n = pread(fd, pid, sizeof pid - 1, 0);
    pid[n > 0 ? n : 0] = '\0';
    close(fd);
    throw InputError("error: another agrl process" +
                     std::string(pid[0] ? " (pid " + base::Printable(pid) + ")" : "") +
                     " is writing " + base::Printable(what) + "; wait for it or stop it first");
  }
  std::string me = std::to_string(getpid());
  if (ftruncate(fd, 0) != 0 || pwrite(fd, me.data(), me.size(), 0) < 0) {
    // The pid is for the message only; the lock is what matters.
  }
  // fd stays open (and locked) for the life of the process.
}

std::string LockHolder(const std::string& lock_path) {
  const int fd = open(lock_path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return "";
  std::string holder;
  if (flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK) {
    char pid[32] = "";
    ssize_t n = pread(fd, pid, sizeof pid - 1, 0);
    pid[n > 0 ? n : 0] = '\0';
    holder = pid[0] ? base::Printable(pid) : "?";
  }
  close(fd);  // releases the shared lock taken to look
  return holder;
}

void RefuseLink(const std::string& path) {
  struct stat st;
  if (lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode))
    throw InputError("error: " + base::Printable(path) +
                     " is a symbolic link; agrl writes only into files and directories it "
                     "made and follows no link it did not (remove the link)");
}

void RefuseControlCharacters(const std::string& path, const std::string& what) {
  if (base::HasControl(path))
    throw InputError("error: " + what + " \"" + base::Printable(path) +
                     "\": the name holds a control character (shown escaped); agrl writes "
                     "names into scripts, logs and YAML, so give one without newlines, tabs or "
                     "escapes");
}

void CheckWritable(const std::string& path) {
  namespace fs = std::filesystem;
  RefuseControlCharacters(path, "the output");
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw InputError("cannot write " + base::Printable(path) +
                     ": it is a directory, expected a file name");
  if (!fs::is_directory(dir, ec))
    throw InputError("cannot write " + base::Printable(path) + ": directory " + dir.string() +
                     " does not exist");
  if (access(dir.c_str(), W_OK) != 0)
    throw InputError("cannot write " + base::Printable(path) + ": directory " + dir.string() +
                     " is not writable");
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

// FILE:LINE:COL, the file's name printable (a hostile name cannot forge a
// line of the message).
std::string Where(const std::string& path, const YAML::Mark& m) {
  return base::Printable(path) + ":" + std::to_string(m.line + 1) + ":" +
         std::to_string(m.column + 1);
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

namespace {

// Duplicate keys anywhere in `n`: an error naming both places.
void RefuseDuplicateKeys(const std::string& path, const YAML::Node& n, int depth = 0) {
  if (depth > 200)
    throw InputError(Where(path, n.Mark()) + ": error: nested more than 200 levels deep");
  if (n.IsSequence()) {
    for (const YAML::Node& e : n) RefuseDuplicateKeys(path, e, depth + 1);
    return;
  }
  if (!n.IsMap()) return;
  std::vector<std::pair<std::string, YAML::Mark>> seen;
  for (const auto& kv : n) {
    if (kv.first.IsScalar()) {
      const std::string& key = kv.first.Scalar();
      for (const auto& [k, mark] : seen)
        if (k == key)
          throw InputError(
              Where(path, kv.first.Mark()) + ": error: duplicate key '" + base::Printable(key) +
              "' (first at line " + std::to_string(mark.line + 1) + ", column " +
              std::to_string(mark.column + 1) + "); each key may appear once in a mapping");
      seen.emplace_back(key, kv.first.Mark());
    }
    RefuseDuplicateKeys(path, kv.second, depth + 1);
  }
}

}  // namespace

namespace {

// Where each document of a YAML stream begins, without building it: the
// first two at most. (yaml-cpp 0.7's LoadAll loops for ever on some
// malformed streams, reporting document after document without moving on:
// a fuzzed task file took 23 GB before it was killed. Two calls of the
// parser are bounded.)
struct DocumentStarts : YAML::EventHandler {
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& m) override { starts.push_back(m); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

YAML::Node ReadYaml(const std::string& path) {
  std::string text = ReadFile(path);  // a missing file or a directory, named as such
  YAML::Node doc;
  DocumentStarts starts;
  try {
    doc = YAML::Load(text);
    std::istringstream in(text);
    YAML::Parser parser(in);
    if (parser.HandleNextDocument(starts)) parser.HandleNextDocument(starts);
  } catch (const YAML::ParserException& e) {
    throw InputError(Where(path, e.mark) + ": error: " + e.msg);
  }
  if (starts.starts.size() > 1)
    throw InputError(Where(path, starts.starts[1]) +
                     ": error: a second YAML document; an agrl file holds one (the first begins "
                     "at line " +
                     std::to_string(starts.starts[0].line + 1) + ")");
  RefuseDuplicateKeys(path, doc);
  return doc;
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
    src.name = base::Printable(path);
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
          throw InputError(base::Printable(path) + ":" + std::to_string(lineno) +
                           ": error: header field " + std::to_string(i + 1) +
                           " is empty; expected a feature name");
        for (const auto& n : names)
          if (n == f)
            throw InputError(base::Printable(path) + ":" + std::to_string(lineno) +
                             ": error: feature '" + base::Printable(f, 60) +
                             "' appears twice in the header");
        names.emplace_back(f);
      }
      continue;
    }
    if (fields.size() != names.size())
      throw InputError(base::Printable(path) + ":" + std::to_string(lineno) + ": error: expected " +
                       std::to_string(names.size()) + " fields (one per header name), found " +
                       std::to_string(fields.size()));
    std::vector<double> row(fields.size());
    for (size_t i = 0; i < fields.size(); ++i) {
      std::string_view f = fields[i];
      double v = 0;
      auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
      if (f.empty() || ec != std::errc() || ptr != f.data() + f.size() || std::isnan(v))
        throw InputError(base::Printable(path) + ":" + std::to_string(lineno) + ": error: field " +
                         std::to_string(i + 1) + " ('" + base::Printable(names[i], 60) + "') is '" +
                         base::Printable(f, 60) + "', expected a number");
      row[i] = v;
    }
    rows.push_back(std::move(row));
  }
  if (names.empty())
    throw InputError(base::Printable(path) +
                     ": error: the file is empty; expected a header line of feature names");
  if (rows.empty())
    throw InputError(base::Printable(path) +
                     ": error: no data rows; a trace has at least one state");
  Eigen::MatrixXd values(static_cast<Eigen::Index>(rows.size()),
                         static_cast<Eigen::Index>(names.size()));
  for (size_t t = 0; t < rows.size(); ++t)
    for (size_t i = 0; i < names.size(); ++i) values(t, i) = rows[t][i];
  return fsa::Trace(std::move(names), std::move(values));
}

}  // namespace agrl::task
