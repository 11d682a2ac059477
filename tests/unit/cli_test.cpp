// The shared command-line parser: option values, flags, positionals and the usage errors.
#include "app/cli.h"

#include <gtest/gtest.h>

namespace bubble {
namespace {

const CommandSpec kSpec{"demo", "[FILE]", "demo command",
                        {{"--size", "WxH", "size"}, {"--json", "", "json"}, {"--steps", "N", "steps"}}, 1};

TEST(Cli, ParsesValuesFlagsAndPositionals) {
    const auto args = parseArgs(kSpec, {"scene.gltf", "--size", "64x32", "--json", "--steps=12"});
    EXPECT_TRUE(args.has("--json"));
    EXPECT_EQ(args.getOr("--size", ""), "64x32");
    EXPECT_EQ(args.integer("--steps", 0, 0, 100), 12);
    ASSERT_EQ(args.positionals().size(), 1u);
    EXPECT_EQ(args.positionals()[0], "scene.gltf");
    EXPECT_EQ(args.integer("--missing", 7, 0, 10), 7);
}

TEST(Cli, GlobalOptionsAreAcceptedEverywhere) {
    const auto args = parseArgs(kSpec, {"--validate", "--device", "1"});
    EXPECT_TRUE(args.has("--validate"));
    EXPECT_EQ(args.getOr("--device", ""), "1");
}

TEST(Cli, RejectsBadUsage) {
    EXPECT_THROW(parseArgs(kSpec, {"--nope"}), UsageError);
    EXPECT_THROW(parseArgs(kSpec, {"--size"}), UsageError);       // missing value
    EXPECT_THROW(parseArgs(kSpec, {"--json=1"}), UsageError);     // flag with a value
    EXPECT_THROW(parseArgs(kSpec, {"a.gltf", "b.gltf"}), UsageError); // one positional only
    const auto args = parseArgs(kSpec, {"--steps", "12x"});
    EXPECT_THROW(args.integer("--steps", 0, 0, 100), UsageError);
    const auto big = parseArgs(kSpec, {"--steps", "1000"});
    EXPECT_THROW(big.integer("--steps", 0, 0, 100), UsageError);
}

TEST(Cli, ParsesSizes) {
    int w = 0, h = 0;
    parseSize("--size", "1280x720", w, h);
    EXPECT_EQ(w, 1280);
    EXPECT_EQ(h, 720);
    for (const char* bad : {"1280", "x720", "0x10", "10x0", "10x10x", "-5x5", "99999x1", "axb"})
        EXPECT_THROW(parseSize("--size", bad, w, h), UsageError) << bad;
}

TEST(Cli, HelpListsCommandAndGlobalOptions) {
    const std::string help = helpText(kSpec);
    EXPECT_NE(help.find("usage: bubble demo [FILE]"), std::string::npos);
    EXPECT_NE(help.find("--size WxH"), std::string::npos);
    EXPECT_NE(help.find("--validate"), std::string::npos);
}

} // namespace
} // namespace bubble
