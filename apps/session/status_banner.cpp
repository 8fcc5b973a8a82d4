#include "apps/session/status_banner.h"

#include <algorithm>
#include <cctype>

namespace af::app {

namespace {

// 3 x 5 glyphs, rows top to bottom, '#' = ink.
const char* glyph(char c) {
  switch (std::toupper(static_cast<unsigned char>(c))) {
    case 'A': return ".#.#.#####.##.#";
    case 'B': return "##.#.###.#.###.";
    case 'C': return ".###..#..#...##";
    case 'D': return "##.#.##.##.###.";
    case 'E': return "####..##.#..###";
    case 'F': return "####..##.#..#..";
    case 'G': return ".###..#.##.#.##";
    case 'H': return "#.##.#####.##.#";
    case 'I': return "###.#..#..#.###";
    case 'J': return "..#..#..##.#.#.";
    case 'K': return "#.##.###.#.##.#";
    case 'L': return "#..#..#..#..###";
    case 'M': return "#.########.##.#";
    case 'N': return "##.#.##.##.##.#";
    case 'O': return ".#.#.##.##.#.#.";
    case 'P': return "##.#.###.#..#..";
    case 'Q': return ".#.#.##.###..##";
    case 'R': return "##.#.###.#.##.#";
    case 'S': return ".###...#...###.";
    case 'T': return "###.#..#..#..#.";
    case 'U': return "#.##.##.##.####";
    case 'V': return "#.##.##.##.#.#.";
    case 'W': return "#.##.########.#";
    case 'X': return "#.##.#.#.#.##.#";
    case 'Y': return "#.##.#.#..#..#.";
    case 'Z': return "###..#.#.#..###";
    case '0': return "####.##.##.####";
    case '1': return ".#.##..#..#.###";
    case '2': return "##...#.#.#..###";
    case '3': return "##...#.#...###.";
    case '4': return "#.##.####..#..#";
    case '5': return "####..##...###.";
    case '6': return ".###..####.####";
    case '7': return "###..#.#..#..#.";
    case '8': return "####.#####.####";
    case '9': return "####.####..###.";
    case '-': return "......###......";
    case ':': return "....#.....#....";
    case '.': return ".............#.";
    case '(': return ".#.#..#..#...#.";
    case ')': return ".#...#..#..#.#.";
    case '/': return "..#..#.#.#..#..";
    case '_': return "............###";
    default: return "...............";
  }
}

}  // namespace

int statusBannerRows(int height) { return std::min(height, std::max(7, std::min(height / 16, 48))); }

void drawStatusBanner(Image& rgb, const std::string& text, const BannerColour& colour) {
  if (rgb.channels != 3 || rgb.width <= 0 || rgb.height <= 0) return;
  const int rows = statusBannerRows(rgb.height);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < rgb.width; ++x)
      for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = colour[size_t(c)];
  // As large as the strip allows, but small enough for the whole text to fit across the frame
  // (what failed comes after "LIVE ONLY"); at scale 1 what does not fit is cut.
  const int fit = (rgb.width - 2) / std::max<int>(1, 4 * int(text.size()));
  const int scale = std::max(1, std::min((rows - 2) / 5, fit));
  const int top = (rows - 5 * scale) / 2, advance = 4 * scale;
  int left = scale;
  for (char ch : text) {
    if (left + 3 * scale > rgb.width) break;
    const char* g = glyph(ch);
    for (int gy = 0; gy < 5; ++gy)
      for (int gx = 0; gx < 3; ++gx) {
        if (g[gy * 3 + gx] != '#') continue;
        for (int sy = 0; sy < scale; ++sy)
          for (int sx = 0; sx < scale; ++sx)
            for (int c = 0; c < 3; ++c) rgb.at(left + gx * scale + sx, top + gy * scale + sy, c) = 0.0f;
      }
    left += advance;
  }
}

}  // namespace af::app
