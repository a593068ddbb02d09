/// @file front_end_test.cpp
/// @brief The CLI's own parts beside the executable: parse errors in zeta's words (the
/// nearest option or command), progress lines off a terminal, and the one line a large
/// render is announced with.

#include "cli/parse_errors.h"
#include "cli/progress_bar.h"
#include "render/render_budget.h"
#include "zeta/options.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <string>

namespace zeta::cli {
namespace front_end_test {

TEST(ParseErrors, EditDistanceCountsInsertionsDeletionsAndSubstitutions)
{
    EXPECT_EQ(editDistance("--step", "--step"), 0u);
    EXPECT_EQ(editDistance("--stpe", "--step"), 2u);
    EXPECT_EQ(editDistance("rendr", "render"), 1u);
    EXPECT_EQ(editDistance("", "abc"), 3u);
    EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
}

TEST(ParseErrors, AnUnknownOptionNamesTheNearestOfTheCommandsOwn)
{
    CLI::App app{"zeta"};
    app.require_subcommand(1);
    CLI::App* render = app.add_subcommand("render", "");
    std::string step, res;
    render->add_option("--step", step);
    render->add_option("--res", res);
    for (const auto& [argv1, expected] :
         {std::pair<std::string, std::string>{"--stpe", "unknown option --stpe (did you mean --step?); see zeta render --help"},
          {"-res", "unknown option -res (did you mean --res?); see zeta render --help"}}) {
        const char* argv[] = {"zeta", "render", argv1.c_str(), "1"};
        try {
            app.parse(4, argv);
            ADD_FAILURE() << "parsed " << argv1;
        } catch (const CLI::ParseError& e) {
            EXPECT_EQ(explainParseError(app, e, 4, argv), expected);
        }
    }
}

TEST(ProgressBar, OffATerminalPrintsAWholeLineNowAndThen)
{
    if (::isatty(STDERR_FILENO)) GTEST_SKIP() << "stderr is a terminal: the bar is drawn in place";
    ::testing::internal::CaptureStderr();
    {
        ProgressBar bar{std::chrono::milliseconds(0)};
        bar.update(0.25);
        bar.update(0.25);  // no new percent: no line
        bar.update(0.5);
        bar.update(1.0);   // the end is the caller's to say
    }
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("zeta: rendering 25% ("), std::string::npos) << err;
    EXPECT_NE(err.find("zeta: rendering 50% ("), std::string::npos) << err;
    EXPECT_EQ(err.find("100%"), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 2) << err;
}

TEST(ProgressBar, OffATerminalWaitsItsIntervalBetweenLines)
{
    if (::isatty(STDERR_FILENO)) GTEST_SKIP() << "stderr is a terminal: the bar is drawn in place";
    ::testing::internal::CaptureStderr();
    {
        ProgressBar bar;
        for (int k = 1; k < 100; ++k) bar.update(k / 100.0);
    }
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(LargeRender, IsAnnouncedPastAQuarterOfMemoryOrManyPixelsOrSamples)
{
    constexpr std::uint64_t kMachine = std::uint64_t(16) << 30;
    RenderBudget small;
    small.pixels = 640 * 480;
    small.imageBytes = 1e7;
    small.samples = 1e9;
    EXPECT_EQ(largeRenderNote(small, kMachine), "");
    RenderBudget memory = small;
    memory.imageBytes = 0.3 * double(kMachine);
    EXPECT_NE(largeRenderNote(memory, kMachine).find("% of this machine's memory"), std::string::npos);
    RenderBudget pixels = small;
    pixels.pixels = 30000ull * 30000ull;
    EXPECT_NE(largeRenderNote(pixels, kMachine).find("900 M pixels"), std::string::npos) << largeRenderNote(pixels, kMachine);
    RenderBudget samples = small;
    samples.samples = 2e11;
    EXPECT_NE(largeRenderNote(samples, kMachine).find("2.00e+11 samples"), std::string::npos)
        << largeRenderNote(samples, kMachine);
}

TEST(OptionTables, EveryChoiceParsesByItsNameAndRefusesOthersNamingTheChoices)
{
    for (const auto& c : Choices<Quadrature>::entries) EXPECT_EQ(parseChoice<Quadrature>("--quadrature", std::string(c.name)), c.value);
    EXPECT_EQ(nameOf(Quadrature::Linear), "linear");
    try {
        parseChoice<SamplerKind>("--sampler", "cubic");
        ADD_FAILURE() << "cubic parsed";
    } catch (const InputError& e) {
        EXPECT_STREQ(e.what(), "--sampler: cubic is not one of trilinear or nearest");
    }
    EXPECT_EQ(parseChoice<VdbRenderCamera>("--camera", "orthographic"), VdbRenderCamera::Orthographic);
    EXPECT_EQ(nameOf(VdbRenderCamera::Orthographic), "ortho");
}

} // namespace front_end_test
} // namespace zeta::cli
