#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "bauvox/core/MessageText.hpp"

using namespace bauvox;

namespace {

/// True if @p text is valid UTF-8 (nlohmann's strict dump throws otherwise).
bool validUtf8(const std::string& text) {
    try {
        (void)nlohmann::json(text).dump();
        return true;
    } catch (const nlohmann::json::type_error&) {
        return false;
    }
}

}  // namespace

TEST(MessageText, PrintableAsciiAndUtf8StayAsTheyAre) {
    EXPECT_EQ(escapeForMessage("temperature [K] (mean)"), "temperature [K] (mean)");
    EXPECT_EQ(escapeForMessage("Temperatur \xC2\xB0" "C, Gr\xC3\xB6\xC3\x9F" "e, \xE6\xB8\xA9\xE5\xBA\xA6, \xF0\x9F\x8C\xA1"),
              "Temperatur \xC2\xB0" "C, Gr\xC3\xB6\xC3\x9F" "e, \xE6\xB8\xA9\xE5\xBA\xA6, \xF0\x9F\x8C\xA1");
    EXPECT_EQ(quoteForMessage("velocity"), "\"velocity\"");
    EXPECT_EQ(escapeForMessage(""), "");
}

TEST(MessageText, ControlBytesBecomeHexEscapes) {
    // A grid name that would clear the terminal, ring the bell and move the cursor.
    EXPECT_EQ(escapeForMessage(std::string("\x1b[2J\x07name\r\n\t", 12)), "\\x1B[2J\\x07name\\x0D\\x0A\\x09");
    EXPECT_EQ(escapeForMessage(std::string("a\0b", 3)), "a\\x00b");
    EXPECT_EQ(escapeForMessage("del\x7f"), "del\\x7F");
    // C1 controls (U+0085, U+009B: the 8-bit CSI) are valid UTF-8 but not printable.
    EXPECT_EQ(escapeForMessage("x\xC2\x85y\xC2\x9B"), "x\\xC2\\x85y\\xC2\\x9B");
    // Right-to-left override and line separator: would reorder or split what the user reads.
    EXPECT_EQ(escapeForMessage("abc\xE2\x80\xAE" "fdp.exe"), "abc\\xE2\\x80\\xAEfdp.exe");
    EXPECT_EQ(escapeForMessage("a\xE2\x80\xA8" "b"), "a\\xE2\\x80\\xA8b");
}

TEST(MessageText, InvalidUtf8BecomesHexEscapesByteByByte) {
    EXPECT_EQ(escapeForMessage("\xFF\xFE"), "\\xFF\\xFE");                          // never valid
    EXPECT_EQ(escapeForMessage("a\x80" "b"), "a\\x80b");                             // lone continuation byte
    EXPECT_EQ(escapeForMessage("end\xE6\xB8"), "end\\xE6\\xB8");                     // truncated sequence
    EXPECT_EQ(escapeForMessage("\xC0\xAF"), "\\xC0\\xAF");                           // overlong '/'
    EXPECT_EQ(escapeForMessage("\xED\xA0\x80"), "\\xED\\xA0\\x80");                  // UTF-16 surrogate
    EXPECT_EQ(escapeForMessage("\xF4\x90\x80\x80"), "\\xF4\\x90\\x80\\x80");         // past U+10FFFF
    EXPECT_EQ(escapeForMessage("\xE6\xB8" "A"), "\\xE6\\xB8" "A") << "a broken sequence does not swallow the next character";
    for (const std::string& raw : {std::string("\xFF\xFE"), std::string("\xC0\xAF"), std::string("x\xE6\xB8")}) {
        EXPECT_FALSE(validUtf8(raw));
        EXPECT_TRUE(validUtf8(escapeForMessage(raw))) << escapeForMessage(raw);
    }
}

TEST(MessageText, EscapesAreUnambiguous) {
    // A name that spells an escape itself is told apart from one that holds the byte.
    EXPECT_EQ(escapeForMessage("\\x1B"), "\\\\x1B");
    EXPECT_NE(escapeForMessage("\\x1B"), escapeForMessage("\x1b"));
    EXPECT_EQ(quoteForMessage("say \"hi\""), "\"say \\\"hi\\\"\"");
    EXPECT_EQ(escapeForMessage("say \"hi\""), "say \"hi\"") << "only the quoted form escapes quotes";
}

TEST(MessageText, LongTextIsCutAtACharacterWithItsSizeSaid) {
    const std::string longName(5000, 'g');
    const std::string shown = escapeForMessage(longName);
    EXPECT_EQ(shown, std::string(kMessageTextLimit, 'g') + "... (5000 bytes)");
    EXPECT_EQ(escapeForMessage("abcdef", 3), "abc... (6 bytes)");
    EXPECT_EQ(escapeForMessage("abc", 3), "abc") << "exactly the limit is not cut";
    // The cut never splits a multi-byte character: three characters of "Größe" are "Grö".
    EXPECT_EQ(escapeForMessage("Gr\xC3\xB6\xC3\x9F" "e", 3), "Gr\xC3\xB6... (7 bytes)");
    // A megabyte of control bytes gives a short message: 80 escapes.
    const std::string shownControls = escapeForMessage(std::string(1 << 20, '\x01'));
    EXPECT_EQ(shownControls.size(), 4 * kMessageTextLimit + std::string("... (1048576 bytes)").size());
}

TEST(MessageText, BoxesReadAsTheirTwoCorners) {
    Box3 box;
    EXPECT_EQ(boxForMessage(box), "empty");
    box.extend(glm::dvec3(-0.3, 0.0, 1.5));
    box.extend(glm::dvec3(12.25, 10.0, 1234567.0));
    EXPECT_EQ(boxForMessage(box), "(-0.3, 0, 1.5) to (12.25, 10, 1.23457e+06)");
}
