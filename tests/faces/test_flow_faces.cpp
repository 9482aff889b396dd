// The flow mapping on detected faces (docs/faces.md): no folds up to K = 8 on small faces, the lattice flow
// against RK4 integration of the velocity, and flow against forward at small K.
#include "core/flow.h"
#include "core/frame.h"
#include "core/image_io.h"
#include "faces/face_features.h"
#include "faces/landmarks.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <filesystem>

namespace simplicia::faces {
namespace {

const std::filesystem::path kSource = SIMPLICIA_SOURCE_DIR;

struct Face {
    std::string file;
    std::vector<Vec2> landmarks;
    ProjectImages images;
};

const Face& smallFace(const std::string& file)
{
    static std::map<std::string, Face> faces;
    auto it = faces.find(file);
    if (it != faces.end()) {
        return it->second;
    }
    static auto detector = LandmarkDetector::load(modelPath());
    if (!detector) {
        ADD_FAILURE() << detector.error().message;
        std::abort();
    }
    Face f;
    f.file = file;
    auto found = detectFaceInFile(*detector, kSource / "tests/data" / file);
    EXPECT_TRUE(found) << (found ? "" : found.error().message);
    if (found) {
        f.landmarks = found->face.landmarks;
    }
    auto img = readImage(kSource / "tests/data" / file);
    EXPECT_TRUE(img);
    if (img) {
        f.images.canvas = Canvas{img->width, img->height, {0, 0, 0, 1}};
        f.images.images.push_back(std::move(*img));
    }
    return faces.emplace(file, std::move(f)).first->second;
}

Project exaggeratedFace(const Face& face, double k, Mapping mapping)
{
    Project p = landmarkProject((kSource / "tests/data" / face.file).string(), "face", face.images.canvas.width,
                                face.images.canvas.height, face.landmarks);
    p.defaults.mapping = mapping;
    auto mean = readMeanShape(modelPath());
    EXPECT_TRUE(mean);
    ExaggerateOptions o;
    o.factor = k;
    EXPECT_TRUE(exaggerate(p, *mean, o));
    return p;
}

class SmallFaceFlow : public testing::TestWithParam<const char*> {};

// The two 180x220 crops of a group photo (faces about 70 px wide), where the forward blend folds from K = 4.
TEST_P(SmallFaceFlow, NoFoldsUpToEightTimes)
{
    const Face& face = smallFace(GetParam());
    ASSERT_EQ(face.landmarks.size(), 68u);
    for (double k : {2.0, 4.0, 6.0, 8.0}) {
        const Project p = exaggeratedFace(face, k, Mapping::Flow);
        WarpCache cache;
        const ForwardGrid& g = cache.grid(p, face.images, frameLayers(p, 0.0).front());
        EXPECT_EQ(countFoldedTriangles(g), 0) << GetParam() << " at K = " << k;
    }
}

INSTANTIATE_TEST_SUITE_P(Solvay, SmallFaceFlow, testing::Values("einstein_solvay1927.png", "curie_solvay1927.png"));

// Every lattice vertex over the image, moved by scaling and squaring, against RK4 integration of dx/ds = v(x).
TEST(FaceFlow, LatticeFlowFollowsRk4AtEightTimes)
{
    const Face& face = smallFace("einstein_solvay1927.png");
    ASSERT_EQ(face.landmarks.size(), 68u);
    const Project p = exaggeratedFace(face, 8.0, Mapping::Flow);
    const ImageLayer layer = frameLayers(p, 0.0).front();
    WarpCache cache;
    const ForwardGrid& g = cache.grid(p, face.images, layer);
    const VelocityField v(layer.pairs);
    double worst = 0.0;
    std::size_t checked = 0;
    for (std::size_t i = 0; i < g.rest.size(); ++i) {
        const Vec2 x = g.rest[i];
        if (x.x < 0 || x.y < 0 || x.x > face.images.canvas.width || x.y > face.images.canvas.height) {
            continue;
        }
        worst = std::max(worst, glm::length(g.moved[i] - integrateFlowRk4(v, x, 32)));
        ++checked;
    }
    RecordProperty("worst_px", std::to_string(worst));
    EXPECT_GT(checked, 2000u);
    EXPECT_LT(worst, 0.25); // px
}

// At small K the flow and the forward blend agree (they are equal to first order).
TEST(FaceFlow, FlowIsCloseToForwardAtSmallK)
{
    const Face& face = smallFace("einstein_solvay1927.png");
    ASSERT_EQ(face.landmarks.size(), 68u);
    const Image flow = renderFrameCpu(exaggeratedFace(face, 1.3, Mapping::Flow), face.images, 0.0);
    const Image forward = renderFrameCpu(exaggeratedFace(face, 1.3, Mapping::Forward), face.images, 0.0);
    const double db = test::psnr(flow, forward);
    RecordProperty("psnr_db", std::to_string(db));
    EXPECT_GE(db, 40.0);
}

} // namespace
} // namespace simplicia::faces
