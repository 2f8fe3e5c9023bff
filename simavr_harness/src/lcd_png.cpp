// Lcd::write_png: the screen as the eye sees it, for docs and reports. The glyphs are libsimavrparts'
// 5 x 7 font (the HD44780 ROM A00, one 5-pixel column per code in a 1280 x 7 strip); the 8th dot row
// of each cell is the cursor row, left dark.
#include <png.h>
#include <simavr/parts/lcd_font.h>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <vector>

#include "../../avr/board/board_map.hpp"
#include "pssim/lcd.hpp"

namespace pssim {

namespace {

constexpr int kDot = 4;                      // px per dot: 3 lit + 1 gap
constexpr int kCellW = 6, kCellH = 9;        // dots per character cell with its gap
constexpr int kMargin = 4 * kDot;
struct Rgb { uint8_t r, g, b; };
constexpr Rgb kBacklight{0x9c, 0xc8, 0x3c}, kDotOff{0x8c, 0xb8, 0x34}, kDotOn{0x1e, 0x32, 0x10};

bool glyph_dot(unsigned char code, int x, int y) {
    if (y >= 7) return false;
    const auto* px = reinterpret_cast<const unsigned char*>(lcd_font.pixel_data) + (y * lcd_font.width + code * 5 + x) * 4;
    return px[3] > 127;  // RGBA: alpha marks the dot
}

}  // namespace

void Lcd::write_png(const std::string& path) const {
    const int w = board::kLcdColumns * kCellW * kDot - kDot + 2 * kMargin;
    const int h = board::kLcdRows * kCellH * kDot - kDot + 2 * kMargin;
    std::vector<Rgb> img(size_t(w) * h, kBacklight);
    for (int row = 0; row < board::kLcdRows; ++row) {
        const std::string text = line(row);
        for (int col = 0; col < board::kLcdColumns; ++col)
            for (int y = 0; y < 8; ++y)
                for (int x = 0; x < 5; ++x) {
                    const bool on = display_on() && glyph_dot(static_cast<unsigned char>(text[col]), x, y);
                    const int px = kMargin + (col * kCellW + x) * kDot, py = kMargin + (row * kCellH + y) * kDot;
                    for (int dy = 0; dy < kDot - 1; ++dy)
                        for (int dx = 0; dx < kDot - 1; ++dx) img[size_t(py + dy) * w + px + dx] = on ? kDotOn : kDotOff;
                }
    }
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "wb"), std::fclose);
    if (!f) throw std::runtime_error(path + ": cannot write the LCD picture");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        throw std::runtime_error(path + ": libpng failed writing the LCD picture");
    }
    png_init_io(png, f.get());
    png_set_IHDR(png, info, png_uint_32(w), png_uint_32(h), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < h; ++y) png_write_row(png, reinterpret_cast<png_const_bytep>(&img[size_t(y) * w]));
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
}

}  // namespace pssim
