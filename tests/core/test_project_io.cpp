// Project files (project-format.md, version 1): parsing, validation messages, saving.
#include "core/file_io.h"
#include "core/image_io.h"
#include "core/project_io.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace simplicia {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

const fs::path kExample = fs::path(SIMPLICIA_SOURCE_DIR) / "tests/data/projects/example.simplicia.json";

std::string readText(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

void writeText(const fs::path& p, const std::string& text)
{
    std::ofstream out(p, std::ios::binary);
    out << text;
}

Json exampleJson()
{
    return Json::parse(readText(kExample));
}

Json J(const char* text)
{
    return Json::parse(text);
}

/// A clean folder for one test under the build's test output folder.
fs::path testDir()
{
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name) {
        if (c == '/') {
            c = '_';
        }
    }
    const fs::path dir = fs::path(SIMPLICIA_TEST_OUTPUT_DIR) / "project_io" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::vector<std::string> listDir(const fs::path& dir)
{
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) {
        names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
}

/// The error message of parsing `text` as "test.json"; empty (and a test failure) when it parses.
std::string errorOf(const std::string& text)
{
    const auto r = parseProject(text, "test.json");
    if (r) {
        ADD_FAILURE() << "expected an error, but the project parsed";
        return {};
    }
    return r.error().message;
}

void expectMessage(const std::string& msg, const std::vector<std::string>& parts)
{
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "not one line: " << msg;
    EXPECT_EQ(msg.rfind("test.json:", 0), 0u) << msg;
    for (const std::string& part : parts) {
        EXPECT_NE(msg.find(part), std::string::npos) << "missing \"" << part << "\" in: " << msg;
    }
}

// ---------------------------------------------------------------------------------------------------------------
// The example of project-format.md.

TEST(ProjectIo, ExampleParsesWithItsValues)
{
    const auto r = loadProject(kExample);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_TRUE(r->warnings.empty());
    const Project& p = r->project;
    ASSERT_TRUE(p.canvas.has_value());
    EXPECT_EQ(p.canvas->width, 512);
    EXPECT_EQ(p.canvas->height, 600);
    EXPECT_EQ(p.canvas->background, glm::dvec4(0.0, 0.0, 0.0, 1.0));
    EXPECT_EQ(p.fps, 30.0);
    EXPECT_EQ(p.duration, 3.0);
    EXPECT_EQ(p.frameCount(), 91);

    ASSERT_EQ(p.images.size(), 2u);
    EXPECT_EQ(p.images[0].id, "a");
    EXPECT_EQ(p.images[0].path, "faces/grace_hopper.jpg");
    EXPECT_FALSE(p.images[0].placement.has_value());
    EXPECT_EQ(p.images[1].id, "b");
    ASSERT_TRUE(p.images[1].placement.has_value());
    // Exact: these decimals parse to the nearest double, as a literal does.
    EXPECT_EQ(p.images[1].placement->scale, 2.3);
    EXPECT_EQ(p.images[1].placement->rotate, -1.5);
    EXPECT_EQ(p.images[1].placement->translate, Vec2(-330.0, -240.0));

    EXPECT_EQ(p.defaults.weight.kind, KernelKind::BeierNeely);
    EXPECT_EQ(p.defaults.weight.a, 4.0);
    EXPECT_EQ(p.defaults.weight.b, 2.0);
    EXPECT_EQ(p.defaults.weight.p, 0.0);
    EXPECT_EQ(p.defaults.weight.l, 1.0);
    EXPECT_EQ(p.defaults.mapping, Mapping::Forward);
    EXPECT_EQ(p.defaults.gridSpacing, 4.0);
    EXPECT_EQ(p.defaults.border, Border::Clamp);

    ASSERT_EQ(p.features.size(), 3u);
    const Feature& nose = p.features[0];
    EXPECT_EQ(nose.id, "nose-tip");
    EXPECT_EQ(nose.kind, SimplexKind::Point);
    EXPECT_EQ(nose.group, "nose");
    ASSERT_EQ(nose.source.size(), 2u);
    EXPECT_EQ(nose.source[0].first, "a");
    EXPECT_EQ(nose.source[0].second, std::vector<Vec2>{Vec2(256, 330)});
    EXPECT_EQ(nose.source[1].first, "b");
    ASSERT_EQ(nose.target.size(), 2u);
    EXPECT_EQ(nose.target[1].t, 3.0);
    EXPECT_EQ(nose.target[1].from, "b");
    EXPECT_TRUE(nose.target[1].points.empty());
    EXPECT_FALSE(nose.weight.has_value());

    const Feature& brow = p.features[1];
    EXPECT_EQ(brow.kind, SimplexKind::Line);
    ASSERT_EQ(brow.target.size(), 3u);
    EXPECT_EQ(brow.target[1].t, 1.5);
    EXPECT_EQ(brow.target[1].points, (std::vector<Vec2>{Vec2(140, 200), Vec2(230, 215)}));
    EXPECT_TRUE(brow.target[1].from.empty());
    EXPECT_EQ(brow.target[1].interp, Interp::Smooth);
    EXPECT_EQ(brow.target[0].interp, Interp::Linear);
    ASSERT_TRUE(brow.weight.has_value());
    EXPECT_EQ(*brow.weight, defaultKernel(KernelKind::Exp)); // exp with mu 40

    const Feature& chin = p.features[2];
    EXPECT_EQ(chin.kind, SimplexKind::Triangle);
    EXPECT_EQ(chin.target[1].motion, Motion::Rigid);
    EXPECT_EQ(chin.target[1].spin, 0);

    ASSERT_EQ(p.blend.size(), 2u);
    EXPECT_EQ(p.blend[1].t, 3.0);
    EXPECT_EQ(p.blend[1].interp, Interp::Ease);
    ASSERT_EQ(p.blend[1].weights.size(), 2u);
    EXPECT_EQ(p.blend[1].weights[0], (std::pair<std::string, double>{"a", 0.0}));
    EXPECT_EQ(p.blend[1].weights[1], (std::pair<std::string, double>{"b", 1.0}));

    EXPECT_TRUE(p.baseDir.is_absolute());
    EXPECT_EQ(fs::weakly_canonical(p.baseDir), fs::weakly_canonical(kExample.parent_path()));
}

TEST(ProjectIo, MinimalProjectTakesTheDocumentedDefaults)
{
    const auto r =
        parseProject(R"({"format": "simplicia", "version": 1, "images": [{"id": "a", "path": "a.png"}]})", "min.json");
    ASSERT_TRUE(r) << r.error().message;
    const Project& p = r->project;
    EXPECT_FALSE(p.canvas.has_value());
    EXPECT_EQ(p.fps, 30.0);
    EXPECT_EQ(p.duration, 0.0);
    EXPECT_EQ(p.frameCount(), 1);
    EXPECT_EQ(p.defaults, Defaults{});
    EXPECT_EQ(p.defaults.weight, defaultProjectKernel());
    EXPECT_TRUE(p.features.empty());
    EXPECT_TRUE(p.blend.empty());
    EXPECT_TRUE(p.baseDir.empty()); // parseProject does not know a folder
}

TEST(ProjectIo, MissingKernelParametersTakeTheKindsDefaults)
{
    for (const char* kind : {"exp", "hermite", "beier-neely"}) {
        Json j = exampleJson();
        j["defaults"]["weight"] = Json{{"kind", kind}};
        const auto r = parseProject(j.dump(), "test.json");
        ASSERT_TRUE(r) << r.error().message;
        KernelKind k{};
        ASSERT_TRUE(parseKernelKind(kind, k));
        EXPECT_EQ(r->project.defaults.weight, defaultKernel(k)) << kind;
    }
    Json j = exampleJson();
    j["defaults"]["weight"] = J(R"({"kind": "beier-neely", "b": 1.5})");
    const auto r = parseProject(j.dump(), "test.json");
    ASSERT_TRUE(r) << r.error().message;
    WeightKernel expected = defaultKernel(KernelKind::BeierNeely);
    expected.b = 1.5;
    EXPECT_EQ(r->project.defaults.weight, expected);
}

TEST(ProjectIo, FeatureWithoutTargetIsAnAnchor)
{
    Json j = exampleJson();
    j["features"][2].erase("target");
    const auto r = parseProject(j.dump(), "test.json");
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_TRUE(r->project.features[2].target.empty());
}

TEST(ProjectIo, CanvasBackgroundIsOptionalAndOpaqueBlack)
{
    Json j = exampleJson();
    j["canvas"].erase("background");
    const auto r = parseProject(j.dump(), "test.json");
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->project.canvas->background, glm::dvec4(0.0, 0.0, 0.0, 1.0));
}

TEST(ProjectIo, IntegralFloatsAreAcceptedAsIntegers)
{
    Json j = exampleJson();
    j["version"] = 1.0;
    j["canvas"]["width"] = 512.0;
    j["features"][2]["target"][1]["spin"] = -2.0;
    const auto r = parseProject(j.dump(), "test.json");
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->project.canvas->width, 512);
    EXPECT_EQ(r->project.features[2].target[1].spin, -2);
}

TEST(ProjectIo, SmallButValidSourcesPass)
{
    // 1e-5 px apart is above the 1e-6 px limit; area 0.5 * 1e-3 * 1e-2 = 5e-6 px^2 is above 1e-6 px^2.
    Json j = exampleJson();
    j["features"][1]["source"]["a"] = J("[[10, 10], [10.00001, 10]]");
    j["features"][2]["source"]["a"] = J("[[0, 0], [0.001, 0], [0, 0.01]]");
    const auto r = parseProject(j.dump(), "test.json");
    EXPECT_TRUE(r) << r.error().message;
}

TEST(ProjectIo, FrameLimitIsInclusive)
{
    // N = round(duration * fps) + 1: 215999 s at 1 fps is exactly kMaxFrames frames.
    Json j = exampleJson();
    j["fps"] = 1;
    j["duration"] = static_cast<double>(kMaxFrames - 1);
    const auto r = parseProject(j.dump(), "test.json");
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->project.frameCount(), kMaxFrames);
}

TEST(ProjectIo, CanvasAtThePixelLimitPasses)
{
    Json j = exampleJson();
    j["canvas"]["width"] = 16384;
    j["canvas"]["height"] = 16384;
    EXPECT_TRUE(parseProject(j.dump(), "test.json"));
    j["canvas"]["width"] = kMaxSide;
    j["canvas"]["height"] = 1;
    EXPECT_TRUE(parseProject(j.dump(), "test.json"));
}

// ---------------------------------------------------------------------------------------------------------------
// Every validation error: one line, "test.json: PATH: what".

struct ErrorCase {
    const char* name;
    std::function<void(Json&)> edit;
    std::vector<std::string> expect;
};

void PrintTo(const ErrorCase& c, std::ostream* os)
{
    *os << c.name;
}

class ProjectIoError : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(ProjectIoError, NamesPathAndProblem)
{
    Json j = exampleJson();
    GetParam().edit(j);
    expectMessage(errorOf(j.dump()), GetParam().expect);
}

// Shorthands into the example: f(i) is features[i], img(i) images[i].
Json& f(Json& j, int i)
{
    return j["features"][static_cast<std::size_t>(i)];
}
Json& img(Json& j, int i)
{
    return j["images"][static_cast<std::size_t>(i)];
}

const ErrorCase kErrorCases[] = {
    // format and version
    {"FormatMissing", [](Json& j) { j.erase("format"); }, {"test.json: format: required field is missing"}},
    {"FormatWrong", [](Json& j) { j["format"] = "blender"; }, {"format: must be \"simplicia\"", "\"blender\""}},
    {"VersionMissing", [](Json& j) { j.erase("version"); }, {"version: required field is missing"}},
    {"VersionOther", [](Json& j) { j["version"] = 2; }, {"version: version 2 is not supported", "version 1"}},
    {"VersionNotInteger", [](Json& j) { j["version"] = 1.5; }, {"version: must be an integer"}},
    // unknown fields, anywhere
    {"UnknownTopLevelField", [](Json& j) { j["colour"] = 1; }, {"test.json: unknown field \"colour\""}},
    {"UnknownKeyField",
     [](Json& j) { f(j, 0)["target"][1]["interpp"] = "smooth"; },
     {"features[0].target[1]: unknown field \"interpp\""}},
    {"UnknownCanvasField", [](Json& j) { j["canvas"]["depth"] = 8; }, {"canvas: unknown field \"depth\""}},
    {"UnknownImageField", [](Json& j) { img(j, 0)["pth"] = "x"; }, {"images[0]: unknown field \"pth\""}},
    {"UnknownPlacementField",
     [](Json& j) { img(j, 1)["placement"]["rotation"] = 3; },
     {"images[1].placement: unknown field \"rotation\""}},
    {"UnknownDefaultsField", [](Json& j) { j["defaults"]["grid"] = 4; }, {"defaults: unknown field \"grid\""}},
    {"UnknownFeatureField", [](Json& j) { f(j, 2)["colour"] = "red"; }, {"features[2]: unknown field \"colour\""}},
    {"UnknownBlendField", [](Json& j) { j["blend"][1]["ease"] = true; }, {"blend[1]: unknown field \"ease\""}},
    {"UnknownKernelField",
     [](Json& j) { j["defaults"]["weight"]["zz"] = 1; },
     {"defaults.weight: unknown field \"zz\""}},
    {"KernelParameterOfAnotherKind",
     [](Json& j) { f(j, 1)["weight"]["b"] = 2; },
     {"features[1].weight: field \"b\" is not a parameter of kind \"exp\"", "mu"}},
    // wrong types
    {"TopLevelWrongType", [](Json& j) { j["fps"] = "30"; }, {"fps: must be a number, not a string"}},
    {"ImagesNotArray", [](Json& j) { j["images"] = Json::object(); }, {"images: must be an array"}},
    {"ImageNotObject", [](Json& j) { img(j, 0) = "a.png"; }, {"images[0]: must be an object, not a string"}},
    {"CanvasNotObject", [](Json& j) { j["canvas"] = J("[512, 600]"); }, {"canvas: must be an object"}},
    {"FeatureIdNotString", [](Json& j) { f(j, 0)["id"] = 5; }, {"features[0].id: must be a string, not a number"}},
    {"GroupNotString", [](Json& j) { f(j, 0)["group"] = nullptr; }, {"features[0].group: must be a string, not null"}},
    {"SourceNotObject",
     [](Json& j) { f(j, 1)["source"] = Json::array(); },
     {"features[1].source: must be an object, not an array"}},
    {"TargetNotArray", [](Json& j) { f(j, 1)["target"] = Json::object(); }, {"features[1].target: must be an array"}},
    {"KeyNotObject", [](Json& j) { f(j, 1)["target"][0] = 0; }, {"features[1].target[0]: must be an object"}},
    {"WeightsNotObject",
     [](Json& j) { j["blend"][0]["weights"] = J("[1, 0]"); },
     {"blend[0].weights: must be an object"}},
    {"DefaultsNotObject", [](Json& j) { j["defaults"] = 4; }, {"defaults: must be an object"}},
    {"KernelNotObject", [](Json& j) { j["defaults"]["weight"] = "exp"; }, {"defaults.weight: must be an object"}},
    {"MappingNotString", [](Json& j) { j["defaults"]["mapping"] = 1; }, {"defaults.mapping: must be a string"}},
    {"BlendNotArray", [](Json& j) { j["blend"] = Json::object(); }, {"blend: must be an array"}},
    {"FeaturesNotArray", [](Json& j) { j["features"] = 1; }, {"features: must be an array"}},
    // missing required fields
    {"ImagesMissing", [](Json& j) { j.erase("images"); }, {"images: required field is missing", "at least one image"}},
    {"ImagesEmpty", [](Json& j) { j["images"] = Json::array(); }, {"images: a project needs at least one image"}},
    {"ImageIdMissing", [](Json& j) { img(j, 1).erase("id"); }, {"images[1].id: required field is missing"}},
    {"ImagePathMissing", [](Json& j) { img(j, 0).erase("path"); }, {"images[0].path: required field is missing"}},
    {"ImageIdEmpty", [](Json& j) { img(j, 0)["id"] = ""; }, {"images[0].id: must not be empty"}},
    {"ImagePathEmpty", [](Json& j) { img(j, 0)["path"] = ""; }, {"images[0].path: must not be empty"}},
    {"FeatureIdMissing", [](Json& j) { f(j, 1).erase("id"); }, {"features[1].id: required field is missing"}},
    {"FeatureKindMissing", [](Json& j) { f(j, 0).erase("kind"); }, {"features[0].kind: required field is missing"}},
    {"FeatureSourceMissing",
     [](Json& j) { f(j, 0).erase("source"); },
     {"features[0].source: required field is missing"}},
    {"KeyTimeMissing",
     [](Json& j) { f(j, 0)["target"][1].erase("t"); },
     {"features[0].target[1].t: required field is missing"}},
    {"BlendWeightsMissing",
     [](Json& j) { j["blend"][0].erase("weights"); },
     {"blend[0].weights: required field is missing"}},
    {"BlendTimeMissing", [](Json& j) { j["blend"][1].erase("t"); }, {"blend[1].t: required field is missing"}},
    {"CanvasHeightMissing", [](Json& j) { j["canvas"].erase("height"); }, {"canvas.height: required field is missing"}},
    {"KernelKindMissing",
     [](Json& j) { j["defaults"]["weight"].erase("kind"); },
     {"defaults.weight.kind: required field is missing"}},
    {"KeyWithoutPointsOrFrom",
     [](Json& j) { f(j, 0)["target"][0].erase("from"); },
     {"features[0].target[0]: needs \"points\" or \"from\""}},
    {"KeyWithPointsAndFrom",
     [](Json& j) { f(j, 0)["target"][0]["points"] = J("[[1, 2]]"); },
     {"features[0].target[0]: has both \"points\" and \"from\""}},
    {"SourceNamesNoImage",
     [](Json& j) { f(j, 0)["source"] = Json::object(); },
     {"features[0].source: must name at least one image"}},
    {"TargetEmpty",
     [](Json& j) { f(j, 0)["target"] = Json::array(); },
     {"features[0].target: must have at least one key", "anchor"}},
    // vertex counts and coordinates
    {"PointWithTwoVertices",
     [](Json& j) { f(j, 0)["source"]["a"] = J("[[1, 2], [3, 4]]"); },
     {"features[0].source.a: a point needs 1 vertex", "got 2"}},
    {"LineWithThreeVertices",
     [](Json& j) { f(j, 1)["source"]["b"] = J("[[1, 2], [3, 4], [5, 6]]"); },
     {"features[1].source.b: a line needs 2 vertices", "got 3"}},
    {"TriangleWithTwoVertices",
     [](Json& j) { f(j, 2)["source"]["a"] = J("[[1, 2], [3, 4]]"); },
     {"features[2].source.a: a triangle needs 3 vertices", "got 2"}},
    {"TargetPointsWrongCount",
     [](Json& j) { f(j, 1)["target"][1]["points"] = J("[[1, 2]]"); },
     {"features[1].target[1].points: a line needs 2 vertices", "got 1"}},
    {"VerticesNotArray", [](Json& j) { f(j, 0)["source"]["a"] = 5; }, {"features[0].source.a: must be an array"}},
    {"CoordinateOneNumber",
     [](Json& j) { f(j, 0)["source"]["a"][0] = J("[1]"); },
     {"features[0].source.a[0]: must be a coordinate [x, y]"}},
    {"CoordinateThreeNumbers",
     [](Json& j) { f(j, 1)["source"]["a"][1] = J("[1, 2, 3]"); },
     {"features[1].source.a[1]: must be a coordinate [x, y]"}},
    {"CoordinateNotNumber",
     [](Json& j) { f(j, 0)["source"]["b"][0][1] = "x"; },
     {"features[0].source.b[0][1]: must be a number, not a string"}},
    {"CoordinateTooLarge",
     [](Json& j) { f(j, 1)["target"][1]["points"][0][0] = 2e9; },
     {"features[1].target[1].points[0][0]", "coordinate limit of 1e9"}},
    {"CoordinateTooNegative",
     [](Json& j) { f(j, 2)["source"]["a"][2][1] = -1.5e9; },
     {"features[2].source.a[2][1]", "coordinate limit"}},
    {"TranslateWrongShape",
     [](Json& j) { img(j, 1)["placement"]["translate"] = 5; },
     {"images[1].placement.translate: must be a coordinate"}},
    {"LandmarksNotArray", [](Json& j) { img(j, 0)["landmarks"] = 5; }, {"images[0].landmarks: must be an array"}},
    {"LandmarkBadCoordinate",
     [](Json& j) { img(j, 0)["landmarks"] = J("[[1, 2], [3]]"); },
     {"images[0].landmarks[1]: must be a coordinate"}},
    // degenerate sources
    {"DegenerateLine",
     [](Json& j) { f(j, 1)["source"]["a"] = J("[[10, 10], [10, 10.0000001]]"); },
     {"features[1].source.a: degenerate line"}},
    {"DegenerateTriangle",
     [](Json& j) { f(j, 2)["source"]["b"] = J("[[0, 0], [10, 10], [20, 20]]"); },
     {"features[2].source.b: degenerate triangle"}},
    {"TinyTriangle",
     [](Json& j) { f(j, 2)["source"]["a"] = J("[[0, 0], [0.001, 0], [0, 0.001]]"); },
     {"features[2].source.a: degenerate triangle"}},
    // ids
    {"DuplicateImageId",
     [](Json& j) { img(j, 1)["id"] = "a"; },
     {"images[1].id: duplicate image id \"a\"", "images[0]"}},
    {"DuplicateFeatureId",
     [](Json& j) { f(j, 2)["id"] = "nose-tip"; },
     {"features[2].id: duplicate feature id \"nose-tip\"", "features[0]"}},
    {"SourceUnknownImage",
     [](Json& j) { f(j, 0)["source"]["c"] = J("[[1, 2]]"); },
     {"features[0].source.c: unknown image \"c\""}},
    {"SourceOddImageIdQuotedInPath",
     [](Json& j) { f(j, 0)["source"]["x.y"] = J("[[1, 2]]"); },
     {"features[0].source[\"x.y\"]: unknown image \"x.y\""}},
    {"FromUnknownImage",
     [](Json& j) { f(j, 0)["target"][0]["from"] = "zz"; },
     {"features[0].target[0].from: unknown image \"zz\""}},
    {"FromImageWithoutSource",
     [](Json& j) { f(j, 0)["source"].erase("b"); },
     {"features[0].target[1].from: feature \"nose-tip\" has no source on image \"b\""}},
    {"BlendUnknownImage",
     [](Json& j) { j["blend"][0]["weights"]["c"] = 1; },
     {"blend[0].weights.c: unknown image \"c\""}},
    // times
    {"KeyTimesNotIncreasing",
     [](Json& j) { f(j, 1)["target"][1]["t"] = 0; },
     {"features[1].target[1].t", "not after the previous key", "strictly increase"}},
    {"KeyTimesDecreasing",
     [](Json& j) { f(j, 1)["target"][2]["t"] = 1; },
     {"features[1].target[2].t", "strictly increase"}},
    {"KeyTimeNegative", [](Json& j) { f(j, 0)["target"][0]["t"] = -1; }, {"features[0].target[0].t", "negative"}},
    {"BlendTimesNotIncreasing", [](Json& j) { j["blend"][1]["t"] = 0; }, {"blend[1].t", "strictly increase"}},
    {"BlendTimeNegative", [](Json& j) { j["blend"][0]["t"] = -0.5; }, {"blend[0].t", "negative"}},
    {"KeyTimeNotNumber",
     [](Json& j) { f(j, 0)["target"][0]["t"] = "0"; },
     {"features[0].target[0].t: must be a number"}},
    // spin, interp, motion and other names
    {"SpinNotInteger",
     [](Json& j) { f(j, 2)["target"][1]["spin"] = 1.5; },
     {"features[2].target[1].spin: must be an integer", "1.5"}},
    {"SpinNotNumber",
     [](Json& j) { f(j, 2)["target"][1]["spin"] = "1"; },
     {"features[2].target[1].spin: must be a number"}},
    {"SpinHuge", [](Json& j) { f(j, 2)["target"][1]["spin"] = 5000000000LL; }, {"features[2].target[1].spin", "limit"}},
    {"InterpUnknown",
     [](Json& j) { f(j, 1)["target"][1]["interp"] = "cubic"; },
     {"features[1].target[1].interp: unknown interp \"cubic\"", "linear, smooth, ease or hold"}},
    {"BlendInterpUnknown",
     [](Json& j) { j["blend"][1]["interp"] = "easy"; },
     {"blend[1].interp: unknown interp \"easy\""}},
    {"MotionUnknown",
     [](Json& j) { f(j, 2)["target"][1]["motion"] = "wobble"; },
     {"features[2].target[1].motion: unknown motion \"wobble\"", "vertex or rigid"}},
    {"RigidOnPoint",
     [](Json& j) { f(j, 0)["target"][1]["motion"] = "rigid"; },
     {"features[0].target[1].motion", "rigid", "point"}},
    {"FeatureKindUnknown",
     [](Json& j) { f(j, 0)["kind"] = "square"; },
     {"features[0].kind: unknown kind \"square\"", "point, line or triangle"}},
    {"MappingUnknown",
     [](Json& j) { j["defaults"]["mapping"] = "backward"; },
     {"defaults.mapping: unknown mapping \"backward\""}},
    {"BorderUnknown", [](Json& j) { j["defaults"]["border"] = "wrap"; }, {"defaults.border: unknown border \"wrap\""}},
    {"KernelKindUnknown",
     [](Json& j) { f(j, 1)["weight"]["kind"] = "gauss"; },
     {"features[1].weight.kind: unknown kernel kind \"gauss\""}},
    // kernel parameters
    {"ExpMuZero", [](Json& j) { f(j, 1)["weight"]["mu"] = 0; }, {"features[1].weight.mu: mu must be"}},
    {"BeierNeelyANegative", [](Json& j) { j["defaults"]["weight"]["a"] = -1; }, {"defaults.weight.a: a must be"}},
    {"BeierNeelyBZero", [](Json& j) { j["defaults"]["weight"]["b"] = 0; }, {"defaults.weight.b: b must be"}},
    {"BeierNeelyPNegative", [](Json& j) { j["defaults"]["weight"]["p"] = -0.5; }, {"defaults.weight.p: p must be"}},
    {"BeierNeelyLZero", [](Json& j) { j["defaults"]["weight"]["l"] = 0; }, {"defaults.weight.l: l must be"}},
    {"HermiteAOutOfRange",
     [](Json& j) { j["defaults"]["weight"] = J(R"({"kind": "hermite", "a": 1.5})"); },
     {"defaults.weight.a", "strictly between 0 and 1"}},
    {"HermiteMuNegative",
     [](Json& j) { f(j, 1)["weight"] = J(R"({"kind": "hermite", "mu": -3})"); },
     {"features[1].weight.mu", "> 0"}},
    {"KernelParameterNotNumber",
     [](Json& j) { f(j, 1)["weight"]["mu"] = "40"; },
     {"features[1].weight.mu: must be a number"}},
    // timing and limits
    {"FpsZero", [](Json& j) { j["fps"] = 0; }, {"fps: must be > 0"}},
    {"FpsNegative", [](Json& j) { j["fps"] = -24; }, {"fps: must be > 0", "-24"}},
    {"DurationNegative", [](Json& j) { j["duration"] = -1; }, {"duration: must be >= 0"}},
    {"TooManyFrames",
     [](Json& j) {
         j["fps"] = 1;
         j["duration"] = static_cast<double>(kMaxFrames);
     },
     {"duration:", "216001 frames", "limit of 216000 frames"}},
    {"TooManyFramesHugeProduct",
     [](Json& j) {
         j["fps"] = 1e300;
         j["duration"] = 1e300;
     },
     {"duration:", "limit of 216000 frames"}},
    {"CanvasWidthZero", [](Json& j) { j["canvas"]["width"] = 0; }, {"canvas.width: must be a positive integer"}},
    {"CanvasHeightNegative",
     [](Json& j) { j["canvas"]["height"] = -5; },
     {"canvas.height: must be a positive integer"}},
    {"CanvasWidthFraction", [](Json& j) { j["canvas"]["width"] = 512.5; }, {"canvas.width: must be an integer"}},
    {"CanvasWidthString", [](Json& j) { j["canvas"]["width"] = "512"; }, {"canvas.width: must be a number"}},
    {"CanvasSideOverLimit",
     [](Json& j) {
         j["canvas"]["width"] = kMaxSide + 1;
         j["canvas"]["height"] = 1;
     },
     {"canvas.width: 32769 px is over the limit of 32768"}},
    {"CanvasPixelsOverLimit",
     [](Json& j) {
         j["canvas"]["width"] = 16385;
         j["canvas"]["height"] = 16384;
     },
     {"canvas: 16385 x 16384", "over the limit of 268435456"}},
    {"BackgroundThreeNumbers",
     [](Json& j) { j["canvas"]["background"] = J("[0, 0, 0]"); },
     {"canvas.background: must be an array of 4 numbers"}},
    {"BackgroundAboveOne",
     [](Json& j) { j["canvas"]["background"][0] = 1.5; },
     {"canvas.background[0]: 1.5 is outside 0..1"}},
    {"BackgroundNegative",
     [](Json& j) { j["canvas"]["background"][3] = -0.1; },
     {"canvas.background[3]", "outside 0..1"}},
    {"GridSpacingZero", [](Json& j) { j["defaults"]["grid_spacing"] = 0; }, {"defaults.grid_spacing: must be > 0"}},
    {"GridSpacingTooFine", [](Json& j) { j["defaults"]["grid_spacing"] = 0.1; }, {"defaults.grid_spacing", "0.25"}},
    {"PlacementScaleZero",
     [](Json& j) { img(j, 1)["placement"]["scale"] = 0; },
     {"images[1].placement.scale: must be > 0"}},
    {"PlacementScaleNegative",
     [](Json& j) { img(j, 1)["placement"]["scale"] = -2; },
     {"images[1].placement.scale: must be > 0"}},
    {"PlacementRotateNotNumber",
     [](Json& j) { img(j, 1)["placement"]["rotate"] = "90"; },
     {"images[1].placement.rotate: must be a number"}},
    // blend weights
    {"BlendWeightNegative",
     [](Json& j) { j["blend"][0]["weights"]["b"] = -0.5; },
     {"blend[0].weights.b: weight -0.5 is negative"}},
    {"BlendWeightsAllZero",
     [](Json& j) { j["blend"][1]["weights"]["b"] = 0; },
     {"blend[1].weights: all weights are 0"}},
    {"BlendWeightsEmpty",
     [](Json& j) { j["blend"][0]["weights"] = Json::object(); },
     {"blend[0].weights: all weights are 0"}},
    {"BlendWeightNotNumber",
     [](Json& j) { j["blend"][0]["weights"]["a"] = true; },
     {"blend[0].weights.a: must be a number, not a boolean"}},
    // landmark ids
    {"LandmarkIdsWrongCount",
     [](Json& j) { f(j, 1)["landmark_ids"] = J("[17]"); },
     {"features[1].landmark_ids: a line needs 2 landmark ids", "got 1"}},
    {"LandmarkIdNotInteger",
     [](Json& j) { f(j, 1)["landmark_ids"] = J("[17, 18.5]"); },
     {"features[1].landmark_ids[1]: must be an integer"}},
    {"LandmarkIdNegative",
     [](Json& j) { f(j, 0)["landmark_ids"] = J("[-1]"); },
     {"features[0].landmark_ids[0]", "out of range"}},
    {"LandmarkIdsNotArray",
     [](Json& j) { f(j, 0)["landmark_ids"] = 30; },
     {"features[0].landmark_ids: must be an array"}},
};

INSTANTIATE_TEST_SUITE_P(ProjectIo, ProjectIoError, ::testing::ValuesIn(kErrorCases),
                         [](const ::testing::TestParamInfo<ErrorCase>& p) { return std::string(p.param.name); });

// Errors that need the raw text: numbers nlohmann turns into infinity, duplicate keys, broken JSON.

TEST(ProjectIo, OverflowingNumberIsNotFinite)
{
    // nlohmann 3.11 refuses such literals while parsing; the message still names the JSON path.
    std::string text = exampleJson().dump();
    const std::size_t at = text.find("[[256,330]]");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 11, "[[256,1e999]]");
    expectMessage(errorOf(text), {"test.json: features[0].source.a[0][1]: is not a finite number", "1e999"});

    Json j = exampleJson();
    std::string t2 = j.dump();
    t2.replace(t2.find("\"fps\":30"), 8, "\"fps\":-1e400");
    expectMessage(errorOf(t2), {"test.json: fps: is not a finite number", "-1e400"});
}

TEST(ProjectIo, DuplicateKeysAreErrors)
{
    std::string text = exampleJson().dump();
    text.replace(text.find("\"version\":1"), 11, "\"version\":1,\"version\":1");
    expectMessage(errorOf(text), {"test.json: duplicate field \"version\""});

    text = exampleJson().dump();
    text.replace(text.find("\"kind\":\"line\""), 13, "\"kind\":\"line\",\"kind\":\"point\"");
    expectMessage(errorOf(text), {"test.json: features[1]: duplicate field \"kind\""});

    text = exampleJson().dump();
    const std::string chinSource = "\"source\":{\"a\":[[200,560]";
    const std::size_t at = text.find(chinSource);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, chinSource.size(), "\"source\":{\"b\":[[0,0],[1,0],[0,1]],\"b\":[[200,560]");
    expectMessage(errorOf(text), {"test.json: features[2].source: duplicate field \"b\""});

    text = exampleJson().dump();
    text.replace(text.find("\"weights\":{\"a\":0"), 16, "\"weights\":{\"a\":0,\"a\":1");
    expectMessage(errorOf(text), {"test.json: blend[1].weights: duplicate field \"a\""});
}

TEST(ProjectIo, BadJsonGivesLineAndColumn)
{
    // Trailing comma: the parser stops at the '}' on line 4, column 1.
    expectMessage(errorOf("{\n  \"format\": \"simplicia\",\n  \"version\": 1,\n}\n"),
                  {"test.json:4:1: invalid JSON:", "syntax error"});
    // Missing comma on line 2 after a two-byte UTF-8 character: columns count bytes, and point (as nlohmann's
    // own messages do) at the last byte of the offending token, the closing quote of "version".
    expectMessage(errorOf("{\"format\": \"simplicia\",\n \"é\": 1 \"version\": 1}"),
                  {"test.json:2:18: invalid JSON:", "unexpected string literal"});
    // Truncated: the error is at the end of the text.
    expectMessage(errorOf("{\"format\": \"simplicia\",\n  \"version\": 1"), {"test.json:2:15: invalid JSON:"});
    expectMessage(errorOf(""), {"test.json:1:1: invalid JSON:"});
    // Comments are not JSON.
    expectMessage(errorOf("{\n// note\n}"), {"test.json:2:1: invalid JSON:"});
}

TEST(ProjectIo, InvalidUtf8IsAOneLineJsonError)
{
    const std::string msg = errorOf("{\"format\": \"simplicia\",\n\"version\": 1, \"images\": [{\"id\": \"a\xff\"}]}");
    expectMessage(msg, {"test.json:2:", "invalid JSON:", "UTF-8"});
    for (char c : msg) {
        EXPECT_TRUE(static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f) << msg;
    }
    // A raw control character inside a string (here a newline) is invalid too, and the message stays one line.
    expectMessage(errorOf("{\"format\": \"simp\nlicia\"}"), {"test.json:1:", "invalid JSON:"});
}

TEST(ProjectIo, TopLevelMustBeAnObject)
{
    expectMessage(errorOf("[1, 2]"), {"test.json: a project must be a JSON object, not an array"});
    expectMessage(errorOf("\"simplicia\""), {"test.json: a project must be a JSON object, not a string"});
}

TEST(ProjectIo, VersionIsCheckedBeforeUnknownFields)
{
    // A newer file may carry fields this version does not know; the version is what the user must hear about.
    Json j = exampleJson();
    j["version"] = 3;
    j["lighting"] = "soft";
    expectMessage(errorOf(j.dump()), {"version: version 3 is not supported"});
}

// ---------------------------------------------------------------------------------------------------------------
// Warnings.

TEST(ProjectIo, RigidSegmentBetweenMirroredTrianglesWarns)
{
    Json j = exampleJson();
    f(j, 2)["target"] = J(R"([{"t": 0, "points": [[0, 0], [10, 0], [0, 10]]},
                              {"t": 1, "points": [[0, 0], [0, 10], [10, 0]], "motion": "rigid"},
                              {"t": 2, "points": [[0, 0], [0, 20], [20, 0]], "motion": "rigid"},
                              {"t": 3, "points": [[0, 0], [10, 0], [0, 10]]}])");
    const auto r = parseProject(j.dump(), "test.json");
    ASSERT_TRUE(r) << r.error().message;
    // Key 1 is mirrored against key 0 (warns); key 2 keeps key 1's orientation; key 3 flips but is not rigid.
    ASSERT_EQ(r->warnings.size(), 1u);
    EXPECT_NE(r->warnings[0].find("test.json: features[2].target[1]:"), std::string::npos) << r->warnings[0];
    EXPECT_NE(r->warnings[0].find("opposite orientation"), std::string::npos) << r->warnings[0];
}

TEST(ProjectIo, RigidSegmentBetweenMirroredFromKeysWarns)
{
    // Image b's chin listed in the other order: the from-keys a -> b are mirror images once placed on the canvas.
    Json j = exampleJson();
    f(j, 2)["source"]["b"] = J("[[272, 300], [228, 300], [250, 318]]");
    const auto r = parseProject(j.dump(), "test.json");
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_EQ(r->warnings.size(), 1u);
    EXPECT_NE(r->warnings[0].find("features[2].target[1]"), std::string::npos) << r->warnings[0];

    // A placement is a rotation and a positive scale: it never mirrors, so a 180 degree turn does not warn.
    Json k = exampleJson();
    img(k, 1)["placement"]["rotate"] = 180;
    const auto r2 = parseProject(k.dump(), "test.json");
    ASSERT_TRUE(r2) << r2.error().message;
    EXPECT_TRUE(r2->warnings.empty());
}

// ---------------------------------------------------------------------------------------------------------------
// Writing.

/// A project touching every field, with numbers that do not print short.
Project richProject()
{
    Project p;
    p.canvas = Canvas{640, 480, glm::dvec4(0.1, 0.2, 1.0 / 3.0, 0.75)};
    p.fps = 23.976;
    p.duration = 2.0 / 3.0;
    ProjectImage a;
    a.id = "a";
    a.path = "faces/ä b.png";
    a.landmarks = {Vec2(1.0 / 3.0, 2.0 / 7.0), Vec2(-0.0, 5e-324), Vec2(123456.789012345678, 1e9)};
    ProjectImage b;
    b.id = "b.2";
    b.path = "/abs/b.jpg";
    b.placement = Placement{1.0 / 3.0, -0.1, Vec2(0.1 + 0.2, -1e-7)};
    ProjectImage c;
    c.id = "c";
    c.path = "c.png";
    c.placement = Placement{}; // present but identity: stays present
    p.images = {a, b, c};
    p.defaults.weight = WeightKernel{KernelKind::Hermite, 77.7, 0.25, 2.0, 0.0, 1.0};
    p.defaults.mapping = Mapping::Inverse;
    p.defaults.gridSpacing = 2.5;
    p.defaults.border = Border::Transparent;

    Feature eye;
    eye.id = "eye \"left\"";
    eye.kind = SimplexKind::Line;
    eye.group = "eyes";
    eye.landmarkIds = {36, 39};
    eye.source = {{"b.2", {Vec2(10.5, 20.25), Vec2(30.125, 20.0)}}, {"a", {Vec2(1, 2), Vec2(3, 4)}}};
    eye.target = {
        GeometryKey{0.0, {}, "a", Interp::Linear, Motion::Vertex, 0},
        GeometryKey{0.1, {Vec2(0.1, 0.2), Vec2(0.3, 0.4)}, "", Interp::Smooth, Motion::Rigid, -3},
        GeometryKey{0.5, {}, "b.2", Interp::Hold, Motion::Vertex, 2},
        GeometryKey{2.0 / 3.0, {Vec2(5, 6), Vec2(7, 8)}, "", Interp::Ease, Motion::Vertex, 0},
    };
    eye.weight = WeightKernel{KernelKind::BeierNeely, 40.0, 0.5, 1.25, 0.5, 3.0};
    Feature anchor;
    anchor.id = "anchor";
    anchor.kind = SimplexKind::Triangle;
    anchor.source = {{"c", {Vec2(0, 0), Vec2(100, 0), Vec2(0, 100)}}};
    Feature dot;
    dot.id = "dot";
    dot.kind = SimplexKind::Point;
    dot.source = {{"a", {Vec2(50, 50)}}};
    dot.target = {GeometryKey{1.0, {Vec2(60, 40)}, "", Interp::Linear, Motion::Vertex, 0}};
    dot.weight = WeightKernel{KernelKind::Exp, 12.5, 0.5, 2.0, 0.0, 1.0}; // other kinds' fields at defaults
    p.features = {eye, anchor, dot};
    p.blend = {BlendKey{0.0, {{"b.2", 0.3}, {"a", 0.7}}, Interp::Linear},
               BlendKey{0.25, {{"c", 1e-9}}, Interp::Smooth}};
    return p;
}

TEST(ProjectIo, SaveLoadRoundTripIsExact)
{
    const fs::path dir = testDir();
    const Project original = richProject();
    const fs::path file = dir / "rich.simplicia.json";
    ASSERT_TRUE(saveProject(original, file));
    const auto r = loadProject(file);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_TRUE(r->warnings.empty());
    // operator== compares every double exactly (tolerance 0): the text must carry them all.
    EXPECT_TRUE(r->project == original);
    EXPECT_EQ(r->project.images[0].landmarks[1].y, 5e-324);
    EXPECT_EQ(r->project.images[1].placement->scale, 1.0 / 3.0);
    EXPECT_EQ(r->project.features[0].target[1].spin, -3);
    EXPECT_EQ(r->project.baseDir, fs::absolute(dir).lexically_normal());

    // Saving what was loaded gives the same bytes.
    const fs::path again = dir / "again.simplicia.json";
    ASSERT_TRUE(saveProject(r->project, again));
    EXPECT_EQ(readText(again), readText(file));
    EXPECT_EQ(serializeProject(r->project), readText(file));
}

TEST(ProjectIo, ExampleReSavesByteIdentically)
{
    const auto r = loadProject(kExample);
    ASSERT_TRUE(r) << r.error().message;
    const std::string text = serializeProject(r->project);
    const auto r2 = parseProject(text, "saved.json");
    ASSERT_TRUE(r2) << r2.error().message;
    EXPECT_TRUE(r2->project == r->project);
    EXPECT_EQ(serializeProject(r2->project), text);
}

TEST(ProjectIo, SavedTextFollowsTheFormatsOrder)
{
    const auto r = loadProject(kExample);
    ASSERT_TRUE(r) << r.error().message;
    const std::string text = serializeProject(r->project);
    EXPECT_EQ(text.rfind("{\n  \"format\": \"simplicia\",\n  \"version\": 1,\n  \"canvas\": ", 0), 0u) << text;
    EXPECT_EQ(text.back(), '\n');
    std::size_t last = 0;
    for (const char* key :
         {"\"canvas\"", "\"fps\"", "\"duration\"", "\"images\"", "\"defaults\"", "\"features\"", "\"blend\""}) {
        const std::size_t at = text.find(std::string("\n  ") + key);
        ASSERT_NE(at, std::string::npos) << key;
        EXPECT_GT(at, last) << key;
        last = at;
    }
    // Short values stay on one line, as in the example; integral numbers are written as integers.
    EXPECT_NE(text.find("{\"id\": \"a\", \"path\": \"faces/grace_hopper.jpg\"}"), std::string::npos) << text;
    EXPECT_NE(text.find("{\"t\": 1.5, \"points\": [[140, 200], [230, 215]], \"interp\": \"smooth\"}"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("\"weight\": {\"kind\": \"beier-neely\", \"a\": 4, \"b\": 2, \"p\": 0, \"l\": 1}"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("\"fps\": 30,"), std::string::npos) << text;
    // Defaults are written explicitly; fields at their defaults on keys are not.
    EXPECT_NE(text.find("\"mapping\": \"forward\""), std::string::npos);
    EXPECT_EQ(text.find("\"motion\": \"vertex\""), std::string::npos);
    EXPECT_EQ(text.find("\"interp\": \"linear\""), std::string::npos);
    for (const std::string& line : [&] {
             std::vector<std::string> lines;
             std::istringstream in(text);
             for (std::string l; std::getline(in, l);) {
                 lines.push_back(l);
             }
             return lines;
         }()) {
        EXPECT_LE(line.size(), 100u) << line;
    }
}

TEST(ProjectIo, AnchorsAndOptionalFieldsAreOmitted)
{
    const std::string text = serializeProject(richProject());
    const Json j = Json::parse(text);
    EXPECT_FALSE(j["features"][1].contains("target"));
    EXPECT_FALSE(j["features"][1].contains("group"));
    EXPECT_FALSE(j["features"][1].contains("landmark_ids"));
    EXPECT_FALSE(j["features"][1].contains("weight"));
    EXPECT_FALSE(j["images"][0].contains("placement"));
    EXPECT_TRUE(j["images"][2].contains("placement"));
    EXPECT_FALSE(j["images"][1].contains("landmarks"));
    EXPECT_EQ(j["features"][2]["weight"], J(R"({"kind": "exp", "mu": 12.5})"));
    Project noCanvas = richProject();
    noCanvas.canvas.reset();
    EXPECT_FALSE(Json::parse(serializeProject(noCanvas)).contains("canvas"));
}

TEST(ProjectIo, SaveReplacesAndLeavesNoTemporaryFile)
{
    const fs::path dir = testDir();
    const fs::path file = dir / "p.simplicia.json";
    writeText(file, "old contents");
    ASSERT_TRUE(saveProject(richProject(), file));
    EXPECT_EQ(listDir(dir), std::vector<std::string>{"p.simplicia.json"});
    EXPECT_EQ(readText(file), serializeProject(richProject()));
    EXPECT_FALSE(fs::exists(tempPathFor(file)));
}

TEST(ProjectIo, SaveIntoMissingFolderFailsCleanly)
{
    const fs::path dir = testDir();
    const fs::path file = dir / "no-such-folder" / "p.simplicia.json";
    const auto r = saveProject(richProject(), file);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find(file.string() + ": cannot write project file"), std::string::npos)
        << r.error().message;
    EXPECT_EQ(r.error().message.find('\n'), std::string::npos);
    EXPECT_TRUE(listDir(dir).empty());
}

TEST(ProjectIo, SaveOverAFolderFailsAndRemovesTheTemporaryFile)
{
    // The rename step fails (the target is a folder): the temporary file must not stay behind.
    const fs::path dir = testDir();
    const fs::path target = dir / "p.simplicia.json";
    fs::create_directory(target);
    const auto r = saveProject(richProject(), target);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("cannot write project file"), std::string::npos) << r.error().message;
    EXPECT_EQ(listDir(dir), std::vector<std::string>{"p.simplicia.json"});
    EXPECT_TRUE(fs::is_directory(target));
}

TEST(ProjectIo, SaveIntoReadOnlyFolderFailsAndKeepsTheOldFile)
{
    const fs::path dir = testDir();
    const fs::path file = dir / "p.simplicia.json";
    writeText(file, "old contents");
    // Root ignores folder permissions, so as root the save runs in a child process that drops to uid/gid 65534
    // (nobody), owning the folder but without write permission on it.
    const bool root = ::geteuid() == 0;
    if (root) {
        ASSERT_EQ(::chown(dir.c_str(), 65534, 65534), 0);
    }
    fs::permissions(dir,
                    fs::perms::owner_read | fs::perms::owner_exec | fs::perms::others_exec | fs::perms::others_read);
    std::string message;
    bool saved = true;
    if (root) {
        int pipeFd[2];
        ASSERT_EQ(::pipe(pipeFd), 0);
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            ::close(pipeFd[0]);
            if (::setgid(65534) != 0 || ::setuid(65534) != 0) {
                ::_exit(3);
            }
            const auto r = saveProject(richProject(), file);
            const std::string msg = r ? std::string() : r.error().message;
            const ssize_t n = ::write(pipeFd[1], msg.data(), msg.size());
            (void)n;
            ::_exit(r ? 1 : 0);
        }
        ::close(pipeFd[1]);
        char buf[512];
        ssize_t n;
        while ((n = ::read(pipeFd[0], buf, sizeof buf)) > 0) {
            message.append(buf, static_cast<std::size_t>(n));
        }
        ::close(pipeFd[0]);
        int status = 0;
        ::waitpid(child, &status, 0);
        ASSERT_TRUE(WIFEXITED(status));
        ASSERT_NE(WEXITSTATUS(status), 3) << "could not drop privileges";
        saved = WEXITSTATUS(status) == 1;
    } else {
        const auto r = saveProject(richProject(), file);
        saved = r.has_value();
        message = r ? std::string() : r.error().message;
    }
    fs::permissions(dir, fs::perms::owner_all);
    ASSERT_FALSE(saved);
    EXPECT_NE(message.find("cannot write project file"), std::string::npos) << message;
    EXPECT_EQ(readText(file), "old contents");
    EXPECT_EQ(listDir(dir), std::vector<std::string>{"p.simplicia.json"});
}

// ---------------------------------------------------------------------------------------------------------------
// Loading files.

TEST(ProjectIo, LoadMissingFileNamesThePath)
{
    const fs::path missing = testDir() / "nope.simplicia.json";
    const auto r = loadProject(missing);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message, missing.string() + ": cannot read project file (No such file or directory)");
}

TEST(ProjectIo, LoadFolderIsAnError)
{
    const fs::path dir = testDir();
    const auto r = loadProject(dir);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find(dir.string() + ": cannot read project file"), std::string::npos)
        << r.error().message;
}

TEST(ProjectIo, LoadErrorsUseThePathAsGiven)
{
    const fs::path dir = testDir();
    writeText(dir / "bad.simplicia.json", "{\"format\": \"simplicia\", \"version\": 1, \"images\": []}");
    const fs::path cwd = fs::current_path();
    fs::current_path(dir);
    const auto r = loadProject("bad.simplicia.json");
    fs::current_path(cwd);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message, "bad.simplicia.json: images: a project needs at least one image");
}

TEST(ProjectIo, RelativePathGivesAnAbsoluteBaseDir)
{
    const fs::path dir = testDir();
    ASSERT_TRUE(saveProject(richProject(), dir / "p.simplicia.json"));
    const fs::path cwd = fs::current_path();
    fs::current_path(dir);
    const auto r = loadProject("p.simplicia.json");
    fs::current_path(cwd);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_TRUE(r->project.baseDir.is_absolute());
    EXPECT_EQ(fs::weakly_canonical(r->project.baseDir), fs::weakly_canonical(dir));
    EXPECT_EQ(r->project.resolvedImagePath(r->project.images[0]), r->project.baseDir / "faces/ä b.png");
}

} // namespace
} // namespace simplicia
