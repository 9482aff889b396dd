// Face landmarks, the features built from them, alignment and exaggeration (docs/faces.md).
// These tests need dlib's model (Debian libdlib-data, installed by scripts/setup.sh): without it they FAIL.
#include "core/image_io.h"
#include "core/project_io.h"
#include "faces/face_features.h"
#include "faces/landmarks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

namespace simplicia::faces {
namespace {

const std::filesystem::path kSource = SIMPLICIA_SOURCE_DIR;

const LandmarkDetector& detector()
{
    static auto d = LandmarkDetector::load(modelPath());
    if (!d) {
        ADD_FAILURE() << d.error().message;
        std::abort();
    }
    return *d;
}

std::vector<Vec2> hopperLandmarks()
{
    static std::vector<Vec2> lm = [] {
        auto found = detectFaceInFile(detector(), kSource / "examples/faces/grace_hopper.jpg");
        EXPECT_TRUE(found) << (found ? "" : found.error().message);
        return found ? found->face.landmarks : std::vector<Vec2>{};
    }();
    return lm;
}

TEST(FaceModel, IsInstalledAndHasTheMeanShape)
{
    auto mean = readMeanShape(modelPath());
    ASSERT_TRUE(mean) << mean.error().message;
    ASSERT_EQ(mean->size(), 68u);
    // The mean face sits in the unit box of a detection: eyes above the mouth, the chin lowest.
    for (const Vec2& p : *mean) {
        EXPECT_GT(p.x, -0.2);
        EXPECT_LT(p.x, 1.2);
        EXPECT_GT(p.y, -0.2);
        EXPECT_LT(p.y, 1.2);
    }
    EXPECT_LT((*mean)[36].y, (*mean)[48].y);
    EXPECT_GT((*mean)[8].y, (*mean)[57].y);
}

TEST(FaceModel, MissingModelNamesThePackage)
{
    auto d = LandmarkDetector::load("/nonexistent/shape_predictor_68_face_landmarks.dat");
    ASSERT_FALSE(d);
    EXPECT_NE(d.error().message.find("libdlib-data"), std::string::npos) << d.error().message;
    EXPECT_EQ(d.error().message.find('\n'), std::string::npos);
}

class SharedFace : public testing::TestWithParam<const char*> {};

TEST_P(SharedFace, LandmarksLandOnTheFace)
{
    auto found = detectFaceInFile(detector(), kSource / GetParam());
    ASSERT_TRUE(found) << found.error().message;
    const DetectedFace& face = found->face;
    ASSERT_EQ(face.landmarks.size(), 68u);
    const double w = face.box.right - face.box.left;
    EXPECT_GT(w, 40.0);
    // Inside the detector box, give or take 15 % of its size (the jaw line runs along the box's edge).
    for (std::size_t i = 0; i < face.landmarks.size(); ++i) {
        EXPECT_TRUE(face.box.contains(face.landmarks[i], 0.15 * w))
            << GetParam() << ": landmark " << i << " at " << face.landmarks[i].x << "," << face.landmarks[i].y;
    }
    // Inner features strictly inside the box.
    for (int i = 17; i < 68; ++i) {
        EXPECT_TRUE(face.box.contains(face.landmarks[static_cast<std::size_t>(i)])) << GetParam() << ": landmark " << i;
    }
    double lowestEye = -1e9;
    double highestMouth = 1e9;
    for (int i = 36; i < 48; ++i) {
        lowestEye = std::max(lowestEye, face.landmarks[static_cast<std::size_t>(i)].y);
    }
    for (int i = 48; i < 68; ++i) {
        highestMouth = std::min(highestMouth, face.landmarks[static_cast<std::size_t>(i)].y);
    }
    EXPECT_LT(lowestEye, highestMouth) << GetParam();
    // The image-left eye (36-41) is left of the image-right one (42-47).
    EXPECT_LT(landmarkPoint(face.landmarks, kDerivedLeftEye).x, landmarkPoint(face.landmarks, kDerivedRightEye).x);
}

INSTANTIATE_TEST_SUITE_P(Faces, SharedFace,
                         testing::Values("examples/faces/grace_hopper.jpg", "examples/faces/eileen_collins.jpg",
                                         "examples/faces/mona_lisa.jpg", "tests/data/einstein_solvay1927.png",
                                         "tests/data/curie_solvay1927.png"));

TEST(FaceDetection, PicksTheFaceNotTheMissionPatch)
{
    // astronaut.png has a round mission patch the HOG detector scores just above 0; the face is at the top.
    auto found = detectFaceInFile(detector(), kSource / "examples/faces/eileen_collins.jpg");
    ASSERT_TRUE(found) << found.error().message;
    EXPECT_LT(found->face.box.bottom, 250.0);
    EXPECT_FALSE(detectFaceInFile(detector(), kSource / "examples/faces/eileen_collins.jpg", 5));
}

TEST(FaceFeatures, ProjectRoundTripsWithLandmarksGroupsAndIds)
{
    const std::vector<Vec2> lm = hopperLandmarks();
    ASSERT_EQ(lm.size(), 68u);
    const Project p = landmarkProject("faces/grace_hopper.jpg", "hopper", 512, 600, lm);
    // Every group of the scheme is present.
    for (const char* g : {"eyes", "brows", "nose", "mouth", "jaw", "cheeks", "forehead", "anchors"}) {
        EXPECT_TRUE(std::any_of(p.features.begin(), p.features.end(), [&](const Feature& f) { return f.group == g; }))
            << g;
    }
    int kinds[4] = {0, 0, 0, 0};
    for (const Feature& f : p.features) {
        ++kinds[static_cast<int>(f.kind)];
        if (f.group == "anchors") {
            EXPECT_TRUE(f.target.empty());
            EXPECT_TRUE(f.landmarkIds.empty());
        } else {
            EXPECT_EQ(f.landmarkIds.size(), static_cast<std::size_t>(vertexCount(f.kind))) << f.id;
            ASSERT_EQ(f.target.size(), 1u);
            EXPECT_EQ(f.target[0].from, "hopper");
        }
    }
    EXPECT_GT(kinds[1], 0);
    EXPECT_GT(kinds[2], 0);
    EXPECT_GT(kinds[3], 0);
    // Loads with no degenerate simplex (the loader rejects degenerate sources), and equals itself after a save.
    const std::filesystem::path dir = std::filesystem::path(SIMPLICIA_TEST_OUTPUT_DIR);
    std::filesystem::create_directories(dir);
    ASSERT_TRUE(saveProject(p, dir / "hopper_landmarks.simplicia.json"));
    auto loaded = loadProject(dir / "hopper_landmarks.simplicia.json");
    ASSERT_TRUE(loaded) << loaded.error().message;
    EXPECT_TRUE(loaded->project == p);
    EXPECT_EQ(loaded->project.images[0].landmarks, lm);
    for (const Feature& f : loaded->project.features) {
        Simplex s;
        s.kind = f.kind;
        for (int v = 0; v < vertexCount(f.kind); ++v) {
            s.v[static_cast<std::size_t>(v)] = f.source[0].second[static_cast<std::size_t>(v)];
        }
        EXPECT_TRUE(validateSource(s).empty()) << f.id;
        EXPECT_GT(simplexLength(s), f.kind == SimplexKind::Point ? 0.5 : 5.0) << f.id;
    }
}

TEST(FaceAlign, FitSimilarityRecoversAKnownOne)
{
    const std::vector<Vec2> lm = hopperLandmarks();
    ASSERT_EQ(lm.size(), 68u);
    Placement truth;
    truth.scale = 0.7;
    truth.rotate = 12.0;
    truth.translate = Vec2(-30.0, 45.0);
    std::vector<Vec2> moved;
    for (const Vec2& p : lm) {
        moved.push_back(truth.apply(p));
    }
    const Placement fit = toPlacement(fitSimilarity(lm, moved));
    EXPECT_NEAR(fit.scale, 0.7, 1e-9);
    EXPECT_NEAR(fit.rotate, 12.0, 1e-7);
    EXPECT_NEAR(fit.translate.x, -30.0, 1e-7);
    EXPECT_NEAR(fit.translate.y, 45.0, 1e-7);
}

/// The target of every landmark vertex after exaggerating the Hopper project by `options`.
struct Exaggerated {
    Project project;
    std::vector<Vec2> aligned;
};
Exaggerated exaggerated(const ExaggerateOptions& options)
{
    const std::vector<Vec2> lm = hopperLandmarks();
    Exaggerated e{landmarkProject("faces/grace_hopper.jpg", "hopper", 512, 600, lm), {}};
    auto mean = readMeanShape(modelPath());
    EXPECT_TRUE(mean);
    EXPECT_TRUE(exaggerate(e.project, *mean, options));
    e.aligned = alignMean(*mean, lm);
    return e;
}

TEST(Exaggerate, FactorOneLeavesTargetsAtTheSources)
{
    ExaggerateOptions o;
    o.factor = 1.0;
    const Exaggerated e = exaggerated(o);
    for (const Feature& f : e.project.features) {
        if (f.landmarkIds.empty()) {
            EXPECT_TRUE(f.target.empty()) << f.id; // anchors stay anchors
            continue;
        }
        ASSERT_EQ(f.target.size(), 1u);
        for (std::size_t v = 0; v < f.target[0].points.size(); ++v) {
            EXPECT_NEAR(f.target[0].points[v].x, f.source[0].second[v].x, 1e-9) << f.id;
            EXPECT_NEAR(f.target[0].points[v].y, f.source[0].second[v].y, 1e-9) << f.id;
        }
    }
}

TEST(Exaggerate, FactorZeroGivesTheAlignedMeanAndDistancesScaleByK)
{
    ExaggerateOptions zero;
    zero.factor = 0.0;
    const Exaggerated e0 = exaggerated(zero);
    ExaggerateOptions big;
    big.factor = 2.5;
    const Exaggerated e2 = exaggerated(big);
    for (std::size_t i = 0; i < e0.project.features.size(); ++i) {
        const Feature& f0 = e0.project.features[i];
        const Feature& f2 = e2.project.features[i];
        for (std::size_t v = 0; v < f0.landmarkIds.size(); ++v) {
            const Vec2 m = landmarkPoint(e0.aligned, f0.landmarkIds[v]);
            const Vec2 s = f0.source[0].second[v];
            EXPECT_NEAR(f0.target[0].points[v].x, m.x, 1e-9) << f0.id;
            EXPECT_NEAR(f0.target[0].points[v].y, m.y, 1e-9) << f0.id;
            // |target - mean| = K |source - mean|, and in the same direction.
            const Vec2 d = f2.target[0].points[v] - m;
            EXPECT_NEAR(d.x, 2.5 * (s.x - m.x), 1e-9) << f2.id;
            EXPECT_NEAR(d.y, 2.5 * (s.y - m.y), 1e-9) << f2.id;
        }
    }
    // The aligned mean is close to the face (least squares over 68 points): within a tenth of the face width.
    const std::vector<Vec2> lm = hopperLandmarks();
    double rms = 0.0;
    for (std::size_t i = 0; i < 68; ++i) {
        const Vec2 d = e0.aligned[i] - lm[i];
        rms += d.x * d.x + d.y * d.y;
    }
    EXPECT_LT(std::sqrt(rms / 68.0), 0.1 * faceWidth(lm));
}

TEST(Exaggerate, RegionsAndKeysOnTheTimeline)
{
    ExaggerateOptions o;
    o.factor = 1.0;
    o.regions = {{"eyes", 3.0}};
    o.at = 2.0;
    const Exaggerated e = exaggerated(o);
    EXPECT_DOUBLE_EQ(e.project.duration, 2.0);
    for (const Feature& f : e.project.features) {
        if (f.landmarkIds.empty()) {
            continue;
        }
        ASSERT_EQ(f.target.size(), 2u) << f.id;
        EXPECT_EQ(f.target[0].t, 0.0);
        EXPECT_EQ(f.target[0].from, "hopper");
        EXPECT_EQ(f.target[1].t, 2.0);
        EXPECT_EQ(f.target[1].interp, Interp::Ease);
        const bool moved = f.target[1].points != f.source[0].second;
        EXPECT_EQ(moved, f.group == "eyes") << f.id;
    }
    // A second key at the same time replaces it; the project still loads.
    Project p = e.project;
    auto mean = readMeanShape(modelPath());
    ASSERT_TRUE(mean);
    ExaggerateOptions again = o;
    again.regions = {{"nose", 2.0}};
    ASSERT_TRUE(exaggerate(p, *mean, again));
    EXPECT_EQ(p.features[0].target.size(), 2u);
    EXPECT_TRUE(parseProject(serializeProject(p), "p.json"));
    ExaggerateOptions bad;
    bad.regions = {{"ears", 2.0}};
    EXPECT_FALSE(exaggerate(p, *mean, bad));
}

TEST(Exaggerate, KeptGroupsKeepTheirTargets)
{
    ExaggerateOptions o;
    o.factor = 3.0;
    o.keepGroups = {"nose"};
    const Exaggerated e = exaggerated(o);
    const Project face = landmarkProject("faces/grace_hopper.jpg", "hopper", 512, 600, hopperLandmarks());
    int kept = 0;
    int moved = 0;
    for (std::size_t i = 0; i < face.features.size(); ++i) {
        const Feature& before = face.features[i];
        const Feature& after = e.project.features[i];
        if (before.group == "nose") {
            EXPECT_EQ(after.target, before.target) << after.id;
            ++kept;
        } else if (!before.landmarkIds.empty()) {
            EXPECT_NE(after.target, before.target) << after.id;
            ++moved;
        }
    }
    EXPECT_EQ(kept, 3);
    EXPECT_GT(moved, 15);
}

TEST(Exaggerate, ParseRegions)
{
    auto r = parseRegions("eyes=2,nose=1.5");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->size(), 2u);
    EXPECT_DOUBLE_EQ(r->at("nose"), 1.5);
    EXPECT_FALSE(parseRegions("eyes"));
    EXPECT_FALSE(parseRegions("eyes=x"));
    EXPECT_FALSE(parseRegions("eyes=2,"));
}

TEST(Morph, LaterFacesArePlacedOnTheFirst)
{
    auto a = detectFaceInFile(detector(), kSource / "examples/faces/grace_hopper.jpg");
    auto b = detectFaceInFile(detector(), kSource / "examples/faces/eileen_collins.jpg");
    ASSERT_TRUE(a && b);
    const Project p =
        morphProject({"a.jpg", "b.jpg"}, {"a", "b"}, 512, 600, {a->face.landmarks, b->face.landmarks}, 2.0, 24.0);
    ASSERT_TRUE(p.images[1].placement);
    const Placement& pl = *p.images[1].placement;
    // Collins's face (~90 px) is scaled up to Hopper's (~200 px).
    EXPECT_GT(pl.scale, 1.8);
    EXPECT_LT(pl.scale, 2.8);
    // The placed eyes land near Hopper's.
    for (int id : {kDerivedLeftEye, kDerivedRightEye}) {
        const Vec2 d = pl.apply(landmarkPoint(b->face.landmarks, id)) - landmarkPoint(a->face.landmarks, id);
        EXPECT_LT(std::hypot(d.x, d.y), 12.0);
    }
    auto parsed = parseProject(serializeProject(p), "morph.json");
    ASSERT_TRUE(parsed) << parsed.error().message;
}

TEST(AddFace, OnAProjectWithFeaturesKeepsThemAndMatchesTheLandmarkProject)
{
    const std::vector<Vec2> lm = hopperLandmarks();
    const Project reference = landmarkProject("faces/grace_hopper.jpg", "hopper", 512, 600, lm);
    // A project of the same image with one hand-placed point and its own anchor.
    Project p;
    ProjectImage img;
    img.id = "hopper";
    img.path = "faces/grace_hopper.jpg";
    p.images.push_back(img);
    Feature mine;
    mine.id = "nose-tip"; // taken by a face feature: the face's gets a suffix
    mine.kind = SimplexKind::Point;
    mine.source.emplace_back("hopper", std::vector<Vec2>{Vec2(10.0, 20.0)});
    GeometryKey k;
    k.points = {Vec2(30.0, 20.0)};
    mine.target.push_back(k);
    p.features.push_back(mine);
    ASSERT_TRUE(addFaceFeatures(p, {"hopper"}, {lm}, 512, 600));
    ASSERT_EQ(p.images[0].landmarks.size(), 68u);
    EXPECT_EQ(p.features.front(), mine);
    // Every face feature of the landmark project is there with the same geometry; the one whose id was taken is
    // renamed; the new features carry the face kernel themselves (the project's default is the user's).
    std::size_t faceFeatures = 0;
    for (const Feature& r : reference.features) {
        if (r.landmarkIds.empty()) {
            continue;
        }
        ++faceFeatures;
        const std::string id = r.id == "nose-tip" ? "nose-tip-2" : r.id;
        const int i = static_cast<int>(
            std::find_if(p.features.begin(), p.features.end(), [&](const Feature& f) { return f.id == id; }) -
            p.features.begin());
        ASSERT_LT(i, static_cast<int>(p.features.size())) << id;
        const Feature& f = p.features[static_cast<std::size_t>(i)];
        EXPECT_EQ(f.source, r.source) << id;
        EXPECT_EQ(f.target, r.target) << id;
        EXPECT_EQ(f.landmarkIds, r.landmarkIds) << id;
        ASSERT_TRUE(f.weight) << id;
        EXPECT_EQ(*f.weight, reference.defaults.weight) << id;
    }
    EXPECT_GT(faceFeatures, 20u);
    EXPECT_EQ(p.features.size(), 1 + faceFeatures + 4);
    EXPECT_EQ(p.defaults, Project{}.defaults);
    // Anchors were added (the project had none).
    EXPECT_EQ(std::count_if(p.features.begin(), p.features.end(),
                            [](const Feature& f) { return f.group == "anchors"; }),
              4);
    auto parsed = parseProject(serializeProject(p), "added.json");
    ASSERT_TRUE(parsed) << parsed.error().message;

    // Detecting again replaces the face features instead of doubling them.
    const std::size_t count = p.features.size();
    ASSERT_TRUE(addFaceFeatures(p, {"hopper"}, {lm}, 512, 600));
    EXPECT_EQ(p.features.size(), count);

    // Bad input: an unknown image, a wrong landmark count.
    Project q = p;
    EXPECT_FALSE(addFaceFeatures(q, {"nobody"}, {lm}, 512, 600));
    EXPECT_FALSE(addFaceFeatures(q, {"hopper"}, {std::vector<Vec2>(5)}, 512, 600));
}

TEST(AddFace, TwoImagesArePlacedAndKeyedLikeAMorph)
{
    auto a = detectFaceInFile(detector(), kSource / "examples/faces/grace_hopper.jpg");
    auto b = detectFaceInFile(detector(), kSource / "examples/faces/eileen_collins.jpg");
    ASSERT_TRUE(a && b);
    const Project reference =
        morphProject({"a.jpg", "b.jpg"}, {"a", "b"}, 512, 600, {a->face.landmarks, b->face.landmarks}, 2.0, 24.0);
    Project p;
    for (const char* id : {"a", "b"}) {
        ProjectImage img;
        img.id = id;
        img.path = std::string(id) + ".jpg";
        p.images.push_back(img);
    }
    p.duration = 2.0;
    ASSERT_TRUE(addFaceFeatures(p, {"a", "b"}, {a->face.landmarks, b->face.landmarks}, 512, 600));
    ASSERT_TRUE(p.images[1].placement);
    const Placement& got = *p.images[1].placement;
    const Placement& want = *reference.images[1].placement;
    EXPECT_NEAR(got.scale, want.scale, 1e-9);
    EXPECT_NEAR(got.rotate, want.rotate, 1e-9);
    EXPECT_NEAR(got.translate.x, want.translate.x, 1e-9);
    EXPECT_NEAR(got.translate.y, want.translate.y, 1e-9);
    for (const Feature& f : p.features) {
        if (f.landmarkIds.empty()) {
            continue;
        }
        ASSERT_EQ(f.target.size(), 2u) << f.id;
        EXPECT_EQ(f.target[0].from, "a");
        EXPECT_EQ(f.target[1].from, "b");
        EXPECT_DOUBLE_EQ(f.target[1].t, 2.0);
    }
    // The dissolve is keyed like the warp, as in the morph command's project.
    EXPECT_EQ(p.blend, reference.blend);
    // Without a duration, a morph gets 3 s per step.
    Project q;
    q.images = p.images;
    q.images[1].placement.reset();
    ASSERT_TRUE(addFaceFeatures(q, {"a", "b"}, {a->face.landmarks, b->face.landmarks}, 512, 600));
    EXPECT_DOUBLE_EQ(q.duration, 3.0);
    ASSERT_EQ(q.blend.size(), 2u);
    EXPECT_DOUBLE_EQ(q.blend[1].t, 3.0);
}

TEST(Exaggerate, EstimateFactorsReadsBackWhatWasApplied)
{
    ExaggerateOptions o;
    o.factor = 2.0;
    o.regions = {{"nose", 3.5}};
    o.at = 1.0;
    const Exaggerated e = exaggerated(o);
    auto mean = readMeanShape(modelPath());
    ASSERT_TRUE(mean);
    // At the key: the applied factors (1e-9: least squares of an exact scaling); at t = 0 the face itself (K = 1);
    // half-way (ease: 0.5 at s = 0.5) half-way between.
    const auto atKey = estimateFactors(e.project, *mean, "hopper", 1.0);
    ASSERT_TRUE(atKey.count("nose") && atKey.count("eyes") && atKey.count(""));
    EXPECT_NEAR(atKey.at("nose"), 3.5, 1e-9);
    EXPECT_NEAR(atKey.at("eyes"), 2.0, 1e-9);
    EXPECT_GT(atKey.at(""), 2.0);
    EXPECT_LT(atKey.at(""), 3.5);
    EXPECT_NEAR(estimateFactors(e.project, *mean, "hopper", 0.0).at("nose"), 1.0, 1e-9);
    EXPECT_NEAR(estimateFactors(e.project, *mean, "hopper", 0.5).at("nose"), 2.25, 1e-9);
    EXPECT_TRUE(estimateFactors(e.project, *mean, "nobody", 0.0).empty());
}

} // namespace
} // namespace simplicia::faces
