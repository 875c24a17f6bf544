// Structure files: the one input format a user writes by hand. Every bad
// input must become an InputError whose one-line message names the source,
// the line and (where it makes sense) the column.
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/Matrices.hpp"
#include "termes/core/InputError.hpp"
#include "termes/core/Limits.hpp"
#include "termes/core/RandomStructure.hpp"
#include "termes/core/StructureFile.hpp"

namespace {

using termes::HeightMap;
using termes::InputError;
using ::testing::HasSubstr;
using ::testing::StartsWith;

/// The message of the InputError that parse_structure throws, or "" (and a
/// test failure) if it throws nothing or something else.
std::string parse_error(std::string_view text, const std::string& source = "f.txt") {
  try {
    termes::parse_structure(text, source);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected InputError for input \"" << text << "\"";
  return {};
}

/// A file in a fresh temporary directory, removed with the object.
class TempFile {
 public:
  TempFile(const std::string& name, std::string_view contents) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           (std::string("termes_structure_") + info->test_suite_name() + "_" + info->name());
    std::filesystem::create_directories(dir_);
    path_ = dir_ / name;
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path dir_, path_;
};

using termes::test::matrix;

TEST(StructureFile, ParsesCommentsBlankLinesTabsAndCrlf) {
  const std::string text =
      "# a header comment\r\n"
      "\r\n"
      "  1\t2  3   # trailing comment\r\n"
      "\t\t\r\n"
      "# between rows\n"
      "4 5\t\t6\r\n"
      "0 0 1000";  // no final newline
  const HeightMap m = termes::parse_structure(text, "f.txt");
  EXPECT_EQ(m, matrix(3, 3, {1, 2, 3, 4, 5, 6, 0, 0, 1000}));
}

TEST(StructureFile, ParsesSingleCellAndRowMajorOrder) {
  EXPECT_EQ(termes::parse_structure("7\n", "f.txt"), matrix(1, 1, {7}));
  const HeightMap m = termes::parse_structure("1 2\n3 4\n5 6\n", "f.txt");
  ASSERT_EQ(m.rows(), 3);
  ASSERT_EQ(m.cols(), 2);
  EXPECT_EQ(m(0, 1), 2);
  EXPECT_EQ(m(2, 0), 5);
}

TEST(StructureFile, ReadsTheBundledGiza) {
  const HeightMap m = termes::read_structure(std::string(TERMES_DATA_DIR) + "/giza.txt");
  EXPECT_EQ(m.rows(), 15);
  EXPECT_EQ(m.cols(), 15);
  EXPECT_EQ(m(7, 7), 8);
  EXPECT_EQ(m(0, 0), 1);
  EXPECT_EQ(m.cast<int64_t>().sum(), 680);
}

TEST(StructureFile, ReadsAFileWithCrlfLineEndings) {
  const TempFile file("crlf.txt", "# crlf\r\n1 2\r\n3 4\r\n");
  EXPECT_EQ(termes::read_structure(file.path()), matrix(2, 2, {1, 2, 3, 4}));
}

TEST(StructureFile, NegativeHeightNamesLineAndColumn) {
  const std::string msg = parse_error("1 2 3\n# comment\n4 5 6\n7 -8 9\n");
  EXPECT_THAT(msg, StartsWith("f.txt:4:3: negative height"));
}

TEST(StructureFile, NegativeHeightAfterTabCountsTheTabAsOneColumn) {
  EXPECT_THAT(parse_error("1\t-2\n"), StartsWith("f.txt:1:3: negative height"));
}

TEST(StructureFile, FractionIsRejectedAtTheDot) {
  const std::string msg = parse_error("1 1.5\n");
  EXPECT_THAT(msg, StartsWith("f.txt:1:4: "));
  EXPECT_THAT(msg, HasSubstr("'.'"));
  EXPECT_THAT(msg, HasSubstr("integers"));
}

TEST(StructureFile, WordIsRejectedAtItsFirstLetter) {
  const std::string msg = parse_error("1 2\n3 abc\n");
  EXPECT_THAT(msg, StartsWith("f.txt:2:3: "));
  EXPECT_THAT(msg, HasSubstr("'a'"));
  EXPECT_THAT(msg, HasSubstr("non-negative integer"));
}

TEST(StructureFile, DigitsFollowedByLettersAreRejected) {
  const std::string msg = parse_error("12x\n");
  EXPECT_THAT(msg, StartsWith("f.txt:1:3: "));
  EXPECT_THAT(msg, HasSubstr("'x'"));
}

TEST(StructureFile, LoneMinusIsRejected) {
  const std::string msg = parse_error("1 - 2\n");
  EXPECT_THAT(msg, StartsWith("f.txt:1:3: "));
  EXPECT_THAT(msg, HasSubstr("'-'"));
}

TEST(StructureFile, RaggedRowsNameBothLines) {
  const std::string msg = parse_error("# c\n1 2 3\n\n4 5\n");
  EXPECT_THAT(msg, StartsWith("f.txt:4: "));
  EXPECT_THAT(msg, HasSubstr("row has 2 values"));
  EXPECT_THAT(msg, HasSubstr("line 2 has 3"));
}

TEST(StructureFile, LongerRowIsRaggedToo) {
  const std::string msg = parse_error("1 2\n3 4 5\n");
  EXPECT_THAT(msg, StartsWith("f.txt:2: "));
  EXPECT_THAT(msg, HasSubstr("row has 3 values"));
}

TEST(StructureFile, EmptyTextIsAnEmptyMatrix) {
  EXPECT_THAT(parse_error(""), StartsWith("f.txt: empty matrix"));
}

TEST(StructureFile, CommentsAndBlankLinesOnlyIsAnEmptyMatrix) {
  EXPECT_THAT(parse_error("# only\n\n   \t\r\n# comments\n"), StartsWith("f.txt: empty matrix"));
}

TEST(StructureFile, MaxHeightIsAcceptedAndOneMoreIsRejected) {
  const std::string max = std::to_string(termes::limits::kMaxHeight);
  const std::string over = std::to_string(termes::limits::kMaxHeight + 1);
  EXPECT_EQ(termes::parse_structure(max + "\n", "f.txt")(0, 0), termes::limits::kMaxHeight);
  const std::string msg = parse_error("0 0\n0 " + over + "\n");
  EXPECT_THAT(msg, StartsWith("f.txt:2:3: height " + over));
  EXPECT_THAT(msg, HasSubstr("above the limit of " + max));
}

TEST(StructureFile, NumberOverflowingInt64IsRejectedNotWrapped) {
  const std::string msg = parse_error("1 99999999999999999999999 2\n");
  EXPECT_THAT(msg, StartsWith("f.txt:1:3: "));
  EXPECT_THAT(msg, HasSubstr("above the limit of " + std::to_string(termes::limits::kMaxHeight)));
}

TEST(StructureFile, LeadingZerosDoNotHideAnOverflow) {
  // Leading zeros are harmless; the value, not the digit count, is limited.
  EXPECT_EQ(termes::parse_structure("0007\n", "f.txt")(0, 0), 7);
  EXPECT_THAT(parse_error("00001001\n"), HasSubstr("above the limit"));
}

TEST(StructureFile, BinaryGarbageNamesTheByte) {
  const std::string garbage("\x00\xff\x01", 3);
  const std::string msg = parse_error(garbage);
  EXPECT_THAT(msg, StartsWith("f.txt:1:1: "));
  EXPECT_THAT(msg, HasSubstr("byte 0x00"));
}

TEST(StructureFile, HighByteAfterNumbersNamesItsColumn) {
  const std::string text = std::string("1 2\n3 ") + '\xff' + "\n";
  const std::string msg = parse_error(text);
  EXPECT_THAT(msg, StartsWith("f.txt:2:3: "));
  EXPECT_THAT(msg, HasSubstr("byte 0xff"));
}

TEST(StructureFile, BinaryGarbageFileIsAnInputErrorNamingThePath) {
  const TempFile file("garbage.bin", std::string("\x00\xff\x01", 3));
  try {
    termes::read_structure(file.path());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), StartsWith(file.path() + ":1:1: "));
  }
}

TEST(StructureFile, MissingFileNamesThePath) {
  const std::string path = "/nonexistent-termes-dir/no-such-structure.txt";
  try {
    termes::read_structure(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), StartsWith(path + ": cannot open"));
  }
}

TEST(StructureFile, ErrorsFromAFileNameThePathAndLine) {
  const TempFile file("neg.txt", "1 2\n3 -4\n");
  try {
    termes::read_structure(file.path());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), StartsWith(file.path() + ":2:3: negative height"));
  }
}

TEST(StructureFile, MessagesAreOneLine) {
  for (std::string_view bad : {"1 -2\n", "1.5\n", "abc\n", "1 2\n3\n", "", "1001\n"}) {
    const std::string msg = parse_error(bad);
    EXPECT_FALSE(msg.empty());
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(StructureFile, FormatThenParseRoundTrips) {
  const HeightMap m = matrix(2, 3, {0, 1, 2, 1000, 4, 0});
  const std::string text = termes::format_structure(m);
  EXPECT_EQ(text, "0 1 2\n1000 4 0\n");
  EXPECT_EQ(termes::parse_structure(text, "round-trip"), m);
}

TEST(StructureFile, RandomStructuresRoundTrip) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const HeightMap m = termes::random_structure(7, 11, 15, 0.5, seed);
    const HeightMap back = termes::parse_structure(termes::format_structure(m), "round-trip");
    EXPECT_EQ(back, m) << "seed " << seed;
    EXPECT_EQ(termes::format_structure(back), termes::format_structure(m));
  }
}

}  // namespace
