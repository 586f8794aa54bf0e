// A deterministic stand-in for libFuzzer so every build runs the fuzz target:
// seeds from a corpus directory, then byte-level mutations (insert, delete,
// replace with bytes and tokens of the grammar, splice) for --runs inputs,
// or until --seconds have passed (for long runs by hand, e.g. under ASan).

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  long runs = 10000;
  double seconds = 0;
  uint64_t seed = 1;
  std::vector<std::string> corpus;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) {
      runs = std::stol(argv[++i]);
    } else if (a == "--seconds" && i + 1 < argc) {
      seconds = std::stod(argv[++i]);
      runs = -1;
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::stoull(argv[++i]);
    } else {
      for (const auto& e : std::filesystem::directory_iterator(a)) {
        std::ifstream in(e.path(), std::ios::binary);
        std::ostringstream ss;
        ss << in.rdbuf();
        corpus.push_back(ss.str());
      }
    }
  }
  if (corpus.empty()) corpus.push_back("F (a & F b)");
  static const char* tokens[] = {
      "F ",   "X ",    " U ", " T ", " G ",          "!",        " & ", " | ", " -> ", "(",     ")",
      "\"",   "<",     "<=",  ">",   " 0.05",        "-",        "*",   "/",   "abs(", "norm(", ",",
      "true", "false", "x",   "red", "\xe2\x97\x87", "\xc2\xac", "\n"};
  std::mt19937_64 rng(seed);
  for (const std::string& s : corpus)
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(s.data()), s.size());
  const auto t0 = std::chrono::steady_clock::now();
  long r = 0;
  for (; runs < 0 || r < runs; ++r) {
    if (runs < 0 && r % 256 == 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds)
      break;
    std::string s = corpus[rng() % corpus.size()];
    int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      size_t pos = s.empty() ? 0 : rng() % (s.size() + 1);
      switch (rng() % 5) {
        case 0:
          s.insert(pos, tokens[rng() % (sizeof tokens / sizeof *tokens)]);
          break;
        case 1:
          if (!s.empty() && pos < s.size()) s.erase(pos, 1 + rng() % 3);
          break;
        case 2:
          if (pos < s.size()) s[pos] = static_cast<char>(rng() & 0xff);
          break;
        case 3:
          s.insert(pos, 1, static_cast<char>(rng() % 128));
          break;
        default: {
          const std::string& other = corpus[rng() % corpus.size()];
          size_t from = other.empty() ? 0 : rng() % other.size();
          s.insert(pos, other.substr(from, rng() % 12));
        }
      }
    }
    if (s.size() > 512) s.resize(512);
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(s.data()), s.size());
    if (rng() % 64 == 0) corpus.push_back(s);  // grow the pool a little
  }
  std::printf("%s: %ld inputs (%zu in the corpus at the end), no failures\n", argv[0], r,
              corpus.size());
  return 0;
}
