// Terminal frames and keys: each view mode writes well-formed escape
// sequences (the kitty, sixel and iTerm2 headers parsed), the view is
// detected from the environment, keys are decoded by name.

#include "media/terminal.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <regex>
#include <string>

#include "media/media.h"

namespace agrl::media {
namespace {

render::Image Gradient(int w, int h) {
  render::Image im;
  im.width = w;
  im.height = h;
  im.rgb.resize(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = im.row(y) + 3 * x;
      p[0] = static_cast<uint8_t>(255 * x / w);
      p[1] = static_cast<uint8_t>(255 * y / h);
      p[2] = 128;
    }
  return im;
}

// Decodes standard base64 (the payload of kitty and iTerm2 images).
std::string Base64Decode(const std::string& in) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  int bits = 0, acc = 0;
  for (char c : in) {
    if (c == '=') break;
    int v = value(c);
    if (v < 0) return "<bad base64>";
    acc = (acc << 6) | v;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xff));
    }
  }
  return out;
}

TEST(TerminalImage, KittyIsAGraphicsCommandWithTheImageSize) {
  TerminalImage t(TermView::kKitty);
  const std::string s = t.Encode(Gradient(320, 160), 40, 20, 8, 16);
  // APC commands: ESC _ G <key=value,...> [; <base64>] ESC \, the image in
  // chunks (m=1 ... m=0).
  std::vector<std::pair<std::string, std::string>> commands;  // keys, payload
  for (size_t i = 0; i < s.size();) {
    ASSERT_EQ(s.compare(i, 3, "\x1b_G"), 0) << "at byte " << i << ": not a kitty command";
    const size_t end = s.find("\x1b\\", i);
    ASSERT_NE(end, std::string::npos) << "unterminated command at byte " << i;
    const std::string body = s.substr(i + 3, end - i - 3);
    const size_t semi = body.find(';');
    commands.emplace_back(body.substr(0, semi),
                          semi == std::string::npos ? "" : body.substr(semi + 1));
    i = end + 2;
  }
  ASSERT_GE(commands.size(), 1u);
  const std::string keys = commands[0].first;
  EXPECT_TRUE(std::regex_match(keys, std::regex("[a-zA-Z]=[0-9A-Za-z]+(,[a-zA-Z]=[0-9A-Za-z]+)*")))
      << keys;
  EXPECT_NE(keys.find("a=T"), std::string::npos) << keys;    // transmit and display
  EXPECT_NE(keys.find("f=100"), std::string::npos) << keys;  // a PNG
  std::smatch cells;
  ASSERT_TRUE(std::regex_search(keys, cells, std::regex("c=([0-9]+),r=([0-9]+)"))) << keys;
  EXPECT_EQ(std::stoi(cells[1]), t.last_cols());
  EXPECT_EQ(std::stoi(cells[2]), t.last_rows());
  EXPECT_EQ(t.last_cols(), 40);
  EXPECT_EQ(t.last_rows(), 10);  // 2:1 pixels in 8 x 16 cells: 40 x 10
  // Chunks of at most 4096 base64 bytes, m=1 but for the last; together a PNG
  // of the image's size.
  std::string payload;
  for (size_t k = 0; k < commands.size(); ++k) {
    EXPECT_NE(commands[k].first.find(k + 1 < commands.size() ? "m=1" : "m=0"), std::string::npos)
        << k;
    EXPECT_LE(commands[k].second.size(), 4096u);
    payload += commands[k].second;
  }
  const std::string png = Base64Decode(payload);
  ASSERT_GE(png.size(), 24u);
  EXPECT_EQ(png.compare(0, 8, "\x89PNG\r\n\x1a\n"), 0);
  auto be32 = [&](size_t at) {
    return (static_cast<uint8_t>(png[at]) << 24) | (static_cast<uint8_t>(png[at + 1]) << 16) |
           (static_cast<uint8_t>(png[at + 2]) << 8) | static_cast<uint8_t>(png[at + 3]);
  };
  EXPECT_EQ(png.compare(12, 4, "IHDR"), 0);
  EXPECT_EQ(be32(16), 320);  // width
  EXPECT_EQ(be32(20), 160);  // height
}

TEST(TerminalImage, SixelHasItsIntroducerRasterAttributesAndTerminator) {
  TerminalImage t(TermView::kSixel);
  const std::string s = t.Encode(Gradient(640, 480), 64, 24, 10, 20);
  // DCS P1;P2;P3 q "Pan;Pad;Ph;Pv  #colour registers  sixel data  ST
  std::smatch m;
  ASSERT_TRUE(std::regex_search(s, m, std::regex("\x1bP([0-9;]*)q\"1;1;([0-9]+);([0-9]+)")))
      << s.substr(0, 60);
  const int w = std::stoi(m[2]), h = std::stoi(m[3]);
  EXPECT_GT(w, 100);
  EXPECT_GT(h, 50);
  EXPECT_LE(w, 640);
  EXPECT_NE(s.find("#0;2;"), std::string::npos);  // an RGB colour register
  ASSERT_GE(s.size(), 2u);
  EXPECT_EQ(s.substr(s.rfind('\x1b')), "\x1b\\");  // ends with ST
  // Between DCS and ST only sixel characters, controls of the sixel syntax and digits.
  const size_t body = s.find('q'), end = s.rfind('\x1b');
  for (size_t i = body + 1; i < end; ++i) {
    const char c = s[i];
    ASSERT_TRUE((c >= '?' && c <= '~') || (c >= '0' && c <= '9') || c == '#' || c == ';' ||
                c == '!' || c == '$' || c == '-' || c == '"')
        << "byte " << i << ": " << static_cast<int>(c);
  }
}

TEST(TerminalImage, ItermIsAnInlineFileOfAnImage) {
  TerminalImage t(TermView::kIterm);
  const std::string s = t.Encode(Gradient(320, 160), 40, 20, 8, 16);
  // OSC 1337 ; File = args : base64 BEL (or ST)
  const std::string intro = "\x1b]1337;File=";
  ASSERT_EQ(s.compare(0, intro.size(), intro), 0) << s.substr(0, 40);
  const size_t colon = s.find(':'), end = s.find_first_of("\x07\x1b", colon);
  ASSERT_NE(colon, std::string::npos);
  ASSERT_NE(end, std::string::npos) << "unterminated";
  const std::string args = s.substr(intro.size(), colon - intro.size());
  const std::string file = Base64Decode(s.substr(colon + 1, end - colon - 1));
  ASSERT_GE(file.size(), 8u);
  // A JPEG file (SOI, then its size as the size= argument says).
  EXPECT_EQ(file.compare(0, 3, "\xff\xd8\xff"), 0) << "payload starts with " << file.substr(0, 4);
  EXPECT_NE(args.find("size=" + std::to_string(file.size())), std::string::npos) << args;
  EXPECT_NE(args.find("width=40;height=10"), std::string::npos) << args;
}

TEST(TerminalImage, SymbolsAreRowsOfColouredCells) {
  for (TermView v : {TermView::kSymbolsTrue, TermView::kSymbols256}) {
    TerminalImage t(v);
    const std::string s = t.Encode(Gradient(320, 160), 40, 20, 10, 20);
    EXPECT_EQ(t.last_cols(), 40);
    EXPECT_EQ(t.last_rows(), 10);  // 2:1 pixels in 1:2 cells
    // Rows end with a newline (the last one too, or not), SGR colours only.
    int rows = 1;
    for (char c : s) rows += c == '\n';
    EXPECT_GE(rows, 10);
    EXPECT_LE(rows, 11);
    const std::regex sgr(v == TermView::kSymbolsTrue ? "\x1b\\[[0-9;]*38;2;[0-9]+;[0-9]+;[0-9]+"
                                                     : "\x1b\\[[0-9;]*38;5;[0-9]+");
    EXPECT_TRUE(std::regex_search(s, sgr)) << ViewName(v);
    // Every escape is a CSI ... m (colours) or ?25l/h: nothing that moves the cursor.
    for (size_t i = s.find('\x1b'); i != std::string::npos; i = s.find('\x1b', i + 1)) {
      ASSERT_EQ(s[i + 1], '[') << i;
      size_t j = i + 2;
      while (j < s.size() && ((s[j] >= '0' && s[j] <= '9') || s[j] == ';' || s[j] == '?')) ++j;
      ASSERT_LT(j, s.size());
      EXPECT_TRUE(s[j] == 'm' || s[j] == 'l' || s[j] == 'h') << "CSI ending " << s[j];
    }
  }
}

TEST(TerminalImage, NoneDrawsNothingAndGeometryFollowsTheBox) {
  TerminalImage none(TermView::kNone);
  EXPECT_TRUE(none.Encode(Gradient(64, 32), 40, 20).empty());
  TerminalImage t(TermView::kSymbolsTrue);
  t.Encode(Gradient(320, 160), 120, 40, 10, 20);
  const int wide = t.last_cols();
  t.Encode(Gradient(320, 160), 60, 40, 10, 20);  // a resize: a new canvas
  EXPECT_EQ(wide, 120);
  EXPECT_EQ(t.last_cols(), 60);
  EXPECT_EQ(t.last_rows(), 15);
}

TEST(TermViews, DetectedFromTheEnvironment) {
  EXPECT_EQ(DetectView({"TERM=xterm-kitty"}), TermView::kKitty);
  EXPECT_EQ(DetectView({"TERM=xterm-256color", "KITTY_WINDOW_ID=1"}), TermView::kKitty);
  EXPECT_EQ(DetectView({"TERM=xterm-256color", "TERM_PROGRAM=iTerm.app"}), TermView::kIterm);
  EXPECT_EQ(DetectView({"TERM=xterm-256color", "TERM_PROGRAM=WezTerm"}), TermView::kIterm);
  EXPECT_EQ(DetectView({"TERM=mlterm"}), TermView::kSixel);
  EXPECT_EQ(DetectView({"TERM=foot"}), TermView::kSixel);
  EXPECT_EQ(DetectView({"TERM=xterm-256color", "COLORTERM=truecolor"}), TermView::kSymbolsTrue);
  EXPECT_EQ(DetectView({"TERM=xterm-256color"}), TermView::kSymbols256);
  // tmux passes no image protocol through: symbols even inside kitty.
  EXPECT_EQ(DetectView({"TERM=tmux-256color", "KITTY_WINDOW_ID=1", "TMUX=/tmp/x,1,0"}),
            TermView::kSymbols256);
  EXPECT_EQ(ParseView("sixel", {}), TermView::kSixel);
  EXPECT_EQ(ParseView("symbols", {"COLORTERM=24bit"}), TermView::kSymbolsTrue);
  EXPECT_EQ(ParseView("auto", {"TERM=xterm-kitty"}), TermView::kKitty);
  try {
    ParseView("ascii", {});
    FAIL() << "no error";
  } catch (const MediaError& e) {
    EXPECT_NE(std::string(e.what()).find("--view 'ascii' is not a view; expected auto, kitty"),
              std::string::npos)
        << e.what();
  }
}

TEST(Keys, DecodedByName) {
  KeyDecoder d;
  std::vector<Key> k;
  d.Feed("w \r\x7f+-q\x03", 8, &k);
  EXPECT_EQ(k,
            (std::vector<Key>{"w", "space", "enter", "backspace", "plus", "minus", "q", "ctrl-c"}));
  k.clear();
  d.Feed("\x1b[", 2, &k);  // a sequence split between reads
  EXPECT_TRUE(k.empty());
  d.Feed("C\x1b[D\x1bOA", 7, &k);
  EXPECT_EQ(k, (std::vector<Key>{"right", "left", "up"}));
  k.clear();
  d.Feed("\x1b", 1, &k);
  EXPECT_TRUE(k.empty());
  d.Flush(&k);
  EXPECT_EQ(k, (std::vector<Key>{"escape"}));
}

TEST(Sparkline, ScalesToTheRangeAndKeepsTheLastValues) {
  EXPECT_EQ(Sparkline({0, 1, 2, 3, 4, 5, 6, 7}, 8), "▁▂▃▄▅▆▇█");
  EXPECT_EQ(Sparkline({100, 0, 7}, 2), "▁█");
  EXPECT_EQ(Sparkline({1, NAN, 1}, 3), "▁ ▁");  // flat: the baseline
  EXPECT_EQ(Sparkline({}, 5), "");
}

}  // namespace
}  // namespace agrl::media
