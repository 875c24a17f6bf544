// PNG output through librsvg: a real PNG of the SVG's size.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "SvgScan.hpp"
#include "TempDir.hpp"
#include "termes/core/InputError.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/render/Render.hpp"

namespace termes::render {
namespace {

uint32_t big_endian(const std::string& bytes, size_t at) {
  uint32_t v = 0;
  for (size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

TEST(RenderPng, IsAPngOfTheSvgsSizeWithPicturePixels) {
  test::TempDir dir;
  const std::string svg =
      render_svg(scene_from_structure(read_structure(TERMES_DATA_DIR "/giza.txt"), "giza.txt"));
  const std::string path = dir.file("giza.png");
  write_png(svg, path);
  const std::string png = test::slurp(path);
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  const test::XmlDoc doc(svg);
  const test::XmlElement& root = doc.elements.front();
  EXPECT_EQ(big_endian(png, 16), static_cast<uint32_t>(std::ceil(root.num("width"))));
  EXPECT_EQ(big_endian(png, 20), static_cast<uint32_t>(std::ceil(root.num("height"))));
  // Compressed, but far from blank: a white image of that size is tiny.
  EXPECT_GT(png.size(), 20000u);
}

TEST(RenderPng, AnUnwritablePathIsAnInputErrorAndBadSvgARuntimeError) {
  const std::string svg = render_svg(scene_from_structure(HeightMap::Constant(1, 1, 2), "t"));
  EXPECT_THROW(write_png(svg, "/nonexistent-dir/x.png"), InputError);
  EXPECT_THROW(write_png("this is not svg", "/tmp/never-written.png"), std::runtime_error);
}

}  // namespace
}  // namespace termes::render
