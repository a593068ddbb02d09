/// TransferFunction: interpolation, validation, and reading ParaView colour-map files.

#include "zeta/transfer_function.h"

#include "support/test_volumes.h"
#include "zeta/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

namespace zeta {
namespace transfer_function_test {

using openvdb::Vec3d;

/// Interpolated values are one multiply-add of numbers of order 1.
constexpr double kInterpolationTolerance = 1e-15;

/// sRGB-decoded values against hand-computed ones: the 5 digits they are given to.
constexpr double kDecodedTolerance = 5e-6;

/// The sRGB EOTF at 0.5: ((0.5 + 0.055) / 1.055)^2.4.
constexpr double kHalfDecoded = 0.214041;

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

/// A colour ramp 0 -> 2 and an extinction ramp, both with an interior point.
TransferFunction
ramp()
{
    TransferFunction tf;
    tf.color = {{0.0, Vec3d(0.0, 0.0, 1.0)}, {1.0, Vec3d(1.0, 0.5, 0.0)}, {3.0, Vec3d(1.0, 1.0, 1.0)}};
    tf.extinction = {{0.5, 0.0}, {1.5, 4.0}, {2.0, 1.0}};
    return tf;
}

void
expectVecNear(const Vec3d& got, const Vec3d& expected, double tolerance)
{
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], expected[i], tolerance) << got << " vs " << expected;
}

TEST(TransferFunction, ExactAtControlPoints)
{
    const TransferFunction tf = ramp();
    for (const auto& [v, c] : tf.color) EXPECT_EQ(tf.colorAt(v), c) << v;
    for (const auto& [v, s] : tf.extinction) EXPECT_EQ(tf.extinctionAt(v), s) << v;
}

TEST(TransferFunction, LinearBetweenControlPoints)
{
    const TransferFunction tf = ramp();
    expectVecNear(tf.colorAt(0.25), Vec3d(0.25, 0.125, 0.75), kInterpolationTolerance);
    expectVecNear(tf.colorAt(2.0), Vec3d(1.0, 0.75, 0.5), kInterpolationTolerance);
    EXPECT_NEAR(tf.extinctionAt(1.0), 2.0, kInterpolationTolerance);
    EXPECT_NEAR(tf.extinctionAt(1.75), 2.5, kInterpolationTolerance);
}

TEST(TransferFunction, ConstantBeyondTheEnds)
{
    const TransferFunction tf = ramp();
    EXPECT_EQ(tf.colorAt(-5.0), Vec3d(0.0, 0.0, 1.0));
    EXPECT_EQ(tf.colorAt(1e300), Vec3d(1.0));
    EXPECT_EQ(tf.colorAt(kInf), Vec3d(1.0));
    EXPECT_EQ(tf.extinctionAt(0.0), 0.0);
    EXPECT_EQ(tf.extinctionAt(-kInf), 0.0);
    EXPECT_EQ(tf.extinctionAt(7.0), 1.0);
}

TEST(TransferFunction, SinglePointIsConstant)
{
    TransferFunction tf;
    tf.color = {{2.0, Vec3d(0.1, 0.2, 0.3)}};
    tf.extinction = {{2.0, 5.0}};
    for (const double v : {-1.0, 2.0, 9.0}) {
        EXPECT_EQ(tf.colorAt(v), Vec3d(0.1, 0.2, 0.3)) << v;
        EXPECT_EQ(tf.extinctionAt(v), 5.0) << v;
    }
}

TEST(TransferFunction, NaNDensityTakesTheFirstValue)
{
    const TransferFunction tf = ramp();
    EXPECT_EQ(tf.colorAt(kNaN), Vec3d(0.0, 0.0, 1.0));
    EXPECT_EQ(tf.extinctionAt(kNaN), 0.0);
}

/// The message of the InputError validate() throws, or "" if it accepts @a tf.
std::string
validationError(const TransferFunction& tf, const std::string& where)
{
    try {
        tf.validate(where);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(TransferFunction, ValidateAcceptsAGoodFunction)
{
    EXPECT_EQ(validationError(ramp(), "scene.json: transfer_function"), "");
}

TEST(TransferFunction, ValidateNamesThePathOfTheProblem)
{
    const std::string where = "scene.json: transfer_function";
    struct Case {
        const char* what;
        TransferFunction tf;
        const char* path;  // expected right after where
    };
    std::vector<Case> cases;
    const auto with = [](auto change) {
        TransferFunction tf = ramp();
        change(tf);
        return tf;
    };
    cases.push_back({"empty colour", with([](auto& tf) { tf.color.clear(); }), ".color:"});
    cases.push_back({"empty extinction", with([](auto& tf) { tf.extinction.clear(); }), ".extinction:"});
    cases.push_back({"equal values", with([](auto& tf) { tf.color[1].first = 0.0; }), ".color[1]:"});
    cases.push_back({"decreasing values", with([](auto& tf) { tf.extinction[2].first = 1.0; }),
                     ".extinction[2]:"});
    cases.push_back({"NaN value", with([](auto& tf) { tf.color[2].first = kNaN; }), ".color[2]:"});
    cases.push_back({"infinite value", with([](auto& tf) { tf.extinction[0].first = -kInf; }),
                     ".extinction[0]:"});
    cases.push_back({"negative colour", with([](auto& tf) { tf.color[0].second[1] = -0.1; }), ".color[0]:"});
    cases.push_back({"NaN colour", with([](auto& tf) { tf.color[2].second[2] = kNaN; }), ".color[2]:"});
    cases.push_back({"infinite colour", with([](auto& tf) { tf.color[1].second[0] = kInf; }), ".color[1]:"});
    cases.push_back({"negative extinction", with([](auto& tf) { tf.extinction[1].second = -1.0; }),
                     ".extinction[1]:"});
    cases.push_back({"NaN extinction", with([](auto& tf) { tf.extinction[1].second = kNaN; }),
                     ".extinction[1]:"});
    for (const Case& c : cases) {
        const std::string m = validationError(c.tf, where);
        EXPECT_EQ(m.rfind(where + c.path, 0), 0u) << c.what << ": " << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << c.what << ": " << m;
    }
    // And they show the offending numbers.
    EXPECT_EQ(validationError(cases[2].tf, where),
              where + ".color[1]: density value 0 is not greater than the previous one (0); values must be "
                      "strictly increasing");
    EXPECT_EQ(validationError(cases[6].tf, where), where + ".color[0]: colour (0, -0.1, 1) must be finite and >= 0");
    EXPECT_EQ(validationError(cases[9].tf, where), where + ".extinction[1]: extinction -1 must be finite and >= 0");
}

/// Writes @a text to @a name in a fresh scratch folder of this test (each call empties it
/// first); returns its path.
std::string
writeFile(const std::string& name, const std::string& text)
{
    const std::string path = (std::filesystem::path(test::scratchFolder()) / name).string();
    std::ofstream(path) << text;
    return path;
}

/// The message of the InputError fromParaViewFile throws, or "" if it reads the file.
std::string
readError(const std::string& path, const std::string& name = "", double extinctionScale = 1.0)
{
    try {
        TransferFunction::fromParaViewFile(path, name, extinctionScale);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

/// A ParaView export (Color Map Editor, File > Export) of two maps, the second with opacity.
const char* const kTwoMaps = R"([
    {
        "ColorSpace" : "Diverging",
        "Name" : "Cool to Warm",
        "RGBPoints" : [ 0, 0.5, 0, 1,   10, 1, 0.04045, 0.5 ]
    },
    {
        "Name" : "Hot",
        "NanColor" : [ 0, 0.5, 1 ],
        "Points" : [ -1, 0, 0.5, 0,   1, 0.8, 0.5, 0,   2, 0.2, 0.25, 1 ],
        "RGBPoints" : [ -1, 0, 0, 0,   2, 1, 1, 1 ]
    }
])";

TEST(TransferFunction, ParaViewColoursAreDecodedFromSrgb)
{
    const TransferFunction tf = TransferFunction::fromParaViewFile(writeFile("cool.json", kTwoMaps), "", 1.0);
    ASSERT_EQ(tf.color.size(), 2u);
    EXPECT_EQ(tf.color[0].first, 0.0);
    EXPECT_EQ(tf.color[1].first, 10.0);
    expectVecNear(tf.color[0].second, Vec3d(kHalfDecoded, 0.0, 1.0), kDecodedTolerance);
    // 0.04045 is the top of the EOTF's linear segment: 0.04045 / 12.92.
    expectVecNear(tf.color[1].second, Vec3d(1.0, 0.04045 / 12.92, kHalfDecoded), kDecodedTolerance);
    // Interpolated in linear RGB, not in the encoded values.
    expectVecNear(tf.colorAt(5.0), (tf.color[0].second + tf.color[1].second) * 0.5, kInterpolationTolerance);
    // No "Points": the extinction is the caller's to fill.
    EXPECT_TRUE(tf.extinction.empty());
}

TEST(TransferFunction, ParaViewPicksTheMapByName)
{
    const std::string path = writeFile("maps.json", kTwoMaps);
    const TransferFunction hot = TransferFunction::fromParaViewFile(path, "Hot", 2.5);
    ASSERT_EQ(hot.color.size(), 2u);
    EXPECT_EQ(hot.color[0].first, -1.0);
    EXPECT_EQ(hot.color[1].second, Vec3d(1.0));
    // Opacity times the scale; midpoint and sharpness ignored, so linear between the points.
    ASSERT_EQ(hot.extinction.size(), 3u);
    EXPECT_EQ(hot.extinction[0], std::make_pair(-1.0, 0.0));
    EXPECT_EQ(hot.extinction[1], std::make_pair(1.0, 0.8 * 2.5));
    EXPECT_EQ(hot.extinction[2], std::make_pair(2.0, 0.2 * 2.5));
    EXPECT_NEAR(hot.extinctionAt(1.5), 0.5 * 2.5, kInterpolationTolerance);
    EXPECT_EQ(validationError(hot, path), "");

    const TransferFunction cool = TransferFunction::fromParaViewFile(path, "Cool to Warm", 1.0);
    EXPECT_EQ(cool.color[1].first, 10.0);
}

TEST(TransferFunction, ParaViewSingleMapObject)
{
    // Not an array but the map object itself: accepted, its paths have no "[K]." prefix.
    const std::string path = writeFile("one.json", R"({"Name": "Gray", "RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1]})");
    const TransferFunction tf = TransferFunction::fromParaViewFile(path, "Gray", 1.0);
    EXPECT_EQ(tf.color.size(), 2u);
    const std::string m = readError(writeFile("bad.json", R"({"RGBPoints": [0, 0, 0]})"));
    EXPECT_NE(m.find("bad.json: RGBPoints: expected a multiple of 4 numbers"), std::string::npos) << m;
}

/// Expects the refusal of a file holding @a text to name it and contain @a expected.
void
expectRefusal(const std::string& text, const std::string& expected, const std::string& name = "")
{
    const std::string path = writeFile("cool.json", text);
    const std::string m = readError(path, name);
    EXPECT_EQ(m.rfind(path + ": ", 0), 0u) << m;
    EXPECT_NE(m.find(expected), std::string::npos) << "expected \"" << expected << "\" in: " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

TEST(TransferFunction, ParaViewMissingFileOrFolder)
{
    const std::string folder = test::scratchFolder();
    const std::string missing = folder + "/missing.json";
    EXPECT_EQ(readError(missing), missing + ": no such file");
    EXPECT_EQ(readError(folder).rfind(folder + ": is a directory", 0), 0u) << readError(folder);
}

TEST(TransferFunction, ParaViewUnreadableFile)
{
    const std::string locked = writeFile("locked.json", kTwoMaps);
    std::filesystem::permissions(locked, std::filesystem::perms::none);
    if (std::ifstream(locked).good()) GTEST_SKIP() << "running as root: permissions do not stop reading";
    EXPECT_EQ(readError(locked), locked + ": cannot be read");
}

TEST(TransferFunction, ParaViewSyntaxErrorsSayWhere)
{
    expectRefusal("[\n  {\"Name\": \"x\",}\n]", "not valid JSON: parse error at line 2, column 16");
    // JSON has no NaN: ParaView never writes one, and a hand-edited one is a syntax error.
    expectRefusal("[{\"RGBPoints\": [NaN, 0, 0, 0]}]", "not valid JSON: parse error at line 1, column 17");
    expectRefusal("[{\"RGBPoints\": [1e999, 0, 0, 0]}]", "not valid JSON: number overflow");
    expectRefusal("", "not valid JSON");
}

TEST(TransferFunction, ParaViewStructureErrorsNameTheJsonPath)
{
    expectRefusal("42", "expected an array of colour maps");
    expectRefusal("[]", "holds no colour map");
    expectRefusal(kTwoMaps, "no colour map named \"Viridis\" (it holds \"Cool to Warm\", \"Hot\")", "Viridis");
    expectRefusal("[{\"RGBPoints\": [0, 0, 0, 0]}]", "no colour map named \"Viridis\" (it holds (unnamed))", "Viridis");
    expectRefusal("[{\"Name\": \"a\", \"RGBPoints\": [0, 0, 0, 0]}, 7]", "[1]: expected a colour map object", "b");
    expectRefusal("[{\"Name\": \"Set\", \"IndexedColors\": [1, 0, 0]}]", "[0].RGBPoints: missing");
    expectRefusal("[{\"RGBPoints\": {\"x\": 1}}]", "[0].RGBPoints: expected an array of numbers");
    expectRefusal("[{\"RGBPoints\": [0, 0, 0, 0, 1, 1, 1]}]", "[0].RGBPoints: expected a multiple of 4 numbers");
    expectRefusal("[{\"RGBPoints\": []}]", "[0].RGBPoints: expected a multiple of 4 numbers");
    expectRefusal("[{\"RGBPoints\": [0, 0, \"0\", 0]}]", "[0].RGBPoints[2]: expected a number");
    expectRefusal("[{\"RGBPoints\": [0, 0, 1.2, 0]}]", "[0].RGBPoints[2]: colour component 1.2 is outside [0, 1]");
    expectRefusal("[{\"RGBPoints\": [0, -0.1, 0, 0]}]", "[0].RGBPoints[1]: colour component -0.1 is outside [0, 1]");
    expectRefusal("[{\"RGBPoints\": [0, 0, 0, 0, 0, 1, 1, 1]}]", "[0].RGBPoints[4]: x 0 is not greater");
    expectRefusal("[{\"RGBPoints\": [1, 0, 0, 0, 0.5, 1, 1, 1]}]", "[0].RGBPoints[4]: x 0.5 is not greater");
    const std::string rgb = "\"RGBPoints\": [0, 0, 0, 0]";
    expectRefusal("[{" + rgb + ", \"Points\": [0, 1, 0.5]}]", "[0].Points: expected a multiple of 4 numbers");
    expectRefusal("[{" + rgb + ", \"Points\": [0, 0, 0.5, 0, 1, 1.5, 0.5, 0]}]",
                  "[0].Points[5]: opacity 1.5 is outside [0, 1]");
    expectRefusal("[{" + rgb + ", \"Points\": [1, 0, 0.5, 0, 1, 1, 0.5, 0]}]", "[0].Points[4]: x 1 is not greater");
    // The path of the map the name picked, not of the first.
    expectRefusal("[{\"Name\": \"a\", " + rgb + "}, {\"Name\": \"b\", \"RGBPoints\": [0, 2, 0, 0]}]",
                  "[1].RGBPoints[1]: colour component 2", "b");
}

TEST(TransferFunction, ParaViewRefusesABadExtinctionScale)
{
    const std::string path = writeFile("cool.json", kTwoMaps);
    for (const double scale : {-1.0, kNaN, kInf}) {
        const std::string m = readError(path, "Hot", scale);
        EXPECT_EQ(m.rfind(path + ": extinction scale", 0), 0u) << m;
    }
}

} // namespace transfer_function_test
} // namespace zeta
