#include <gtest/gtest.h>

#include "bauvox/core/DelimitedText.hpp"

using namespace bauvox::delimited;

TEST(DelimitedText, DetectsDelimitersAndSplitsQuotedFields) {
    EXPECT_EQ(detectDelimiter("1,2,3"), ',');
    EXPECT_EQ(detectDelimiter("1;2;3"), ';');
    EXPECT_EQ(detectDelimiter("1\t2\t3"), '\t');
    EXPECT_EQ(detectDelimiter("1  2 3"), kWhitespace);
    EXPECT_EQ(splitFields(" a , \"b, c\" ,,d ", ','), (std::vector<std::string>{"a", "b, c", "", "d"}));
    EXPECT_EQ(splitFields("\"say \"\"hi\"\"\",x", ','), (std::vector<std::string>{"say \"hi\"", "x"}));
    EXPECT_EQ(splitFields("  1.5\t 2   3  ", kWhitespace), (std::vector<std::string>{"1.5", "2", "3"}));
    EXPECT_TRUE(splitFields("   ", ',').empty());
}

TEST(DelimitedText, ParsesOnlyWholeFiniteNumbers) {
    EXPECT_EQ(parseNumber("1.25"), 1.25);
    EXPECT_EQ(parseNumber("+3e2"), 300.0);
    EXPECT_EQ(parseNumber("-0.5"), -0.5);
    for (const char* bad : {"", "1.2.3", "1,5", "nan", "inf", "1e999", "12a", " 1", "+"}) {
        EXPECT_FALSE(parseNumber(bad)) << bad;
    }
}

TEST(DelimitedText, RecognisesCommentsButNotCloudCompareHeaders) {
    EXPECT_TRUE(isCommentOrBlank(""));
    EXPECT_TRUE(isCommentOrBlank("# x y z"));
    EXPECT_TRUE(isCommentOrBlank("// comment"));
    EXPECT_FALSE(isCommentOrBlank("//X,Y,Z"));
    EXPECT_FALSE(isCommentOrBlank("1 2 3"));
    EXPECT_EQ(trimLine("  a b \r"), "a b");
    EXPECT_EQ(lowerCase("Local_X"), "local_x");
}
