#include "video/stmap.h"

#include "core/forward_grid.h"
#include "core/file_io.h"
#include "core/raster.h"
#include "core/translation_field.h"
#include "video/ffmpeg_ptr.h"

namespace simplicia::video {

Image stmapImage(const Project& project, const ProjectImages& images, double t)
{
    const Canvas& canvas = images.canvas;
    Image out(canvas.width, canvas.height, glm::vec4(0.0f));
    if (images.images.empty()) {
        return out;
    }
    // The first image's warp whatever the blend says: a copy without the blend track draws only it.
    Project first = project;
    first.blend.clear();
    const std::vector<ImageLayer> layers = frameLayers(first, t);
    if (layers.empty()) {
        return out;
    }
    const ImageLayer& layer = layers.front();
    const Image& texture = images.images[static_cast<std::size_t>(layer.imageIndex)];
    const Placement placement =
        project.images[static_cast<std::size_t>(layer.imageIndex)].placement.value_or(Placement{});
    // A texture whose colour is its own normalised coordinate: sampling it bilinearly anywhere inside returns the
    // (u, v) of the sample point exactly, since bilinear interpolation reproduces a linear ramp.
    Image uv(texture.width, texture.height);
    for (int y = 0; y < texture.height; ++y) {
        for (int x = 0; x < texture.width; ++x) {
            uv.set(x, y,
                   glm::vec4(static_cast<float>((x + 0.5) / texture.width),
                             static_cast<float>(1.0 - (y + 0.5) / texture.height), 0.0f, 1.0f));
        }
    }
    if (project.defaults.mapping == Mapping::Inverse) {
        inverseWarp(TranslationField::inverseOf(layer.pairs), uv, placement, project.defaults.border, out);
    } else if (project.defaults.mapping == Mapping::Flow) {
        WarpCache cache(GridKind::Uniform);
        rasterizeGrid(cache.grid(first, images, layer), uv, out);
    } else {
        const TranslationField field(layer.pairs);
        const ForwardGrid grid =
            buildForwardGrid(texture.width, texture.height, canvas.width, canvas.height, placement, field,
                             GridOptions{project.defaults.gridSpacing, project.defaults.border});
        rasterizeGrid(grid, uv, out);
    }
    // Un-premultiply the partly covered edge pixels, so R and G stay coordinates.
    for (std::size_t i = 0; i < out.rgba.size(); i += 4) {
        const float a = out.rgba[i + 3];
        if (a > 0.0f && a < 1.0f) {
            out.rgba[i] /= a;
            out.rgba[i + 1] /= a;
        }
    }
    return out;
}

Expected<void> writeExrFloat(const std::filesystem::path& path, const Image& image)
{
    quietFfmpegLogs();
    const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_EXR);
    if (!codec) {
        return fail("this FFmpeg has no EXR encoder");
    }
    CodecContextPtr enc(avcodec_alloc_context3(codec));
    enc->width = image.width;
    enc->height = image.height;
    enc->pix_fmt = AV_PIX_FMT_GBRAPF32;
    enc->time_base = AVRational{1, 1};
    AVDictionary* opts = nullptr;
    av_dict_set(&opts, "format", "float", 0);
    av_dict_set(&opts, "compression", "zip16", 0);
    const int r = avcodec_open2(enc.get(), codec, &opts);
    av_dict_free(&opts);
    if (r < 0) {
        return fail(path.string() + ": cannot open the EXR encoder (" + avError(r) + ")");
    }
    FramePtr frame(av_frame_alloc());
    frame->format = AV_PIX_FMT_GBRAPF32;
    frame->width = image.width;
    frame->height = image.height;
    if (av_frame_get_buffer(frame.get(), 0) < 0) {
        return fail("out of memory for an EXR frame");
    }
    // GBRAP planes: 0 = G, 1 = B, 2 = R, 3 = A.
    constexpr int kChannelOfPlane[4] = {1, 2, 0, 3};
    for (int p = 0; p < 4; ++p) {
        for (int y = 0; y < image.height; ++y) {
            auto* row = reinterpret_cast<float*>(frame->data[p] + static_cast<std::ptrdiff_t>(y) * frame->linesize[p]);
            for (int x = 0; x < image.width; ++x) {
                row[x] = image.rgba[image.index(x, y) + static_cast<std::size_t>(kChannelOfPlane[p])];
            }
        }
    }
    PacketPtr packet(av_packet_alloc());
    if (avcodec_send_frame(enc.get(), frame.get()) < 0 || avcodec_receive_packet(enc.get(), packet.get()) < 0) {
        return fail(path.string() + ": the EXR encoder failed");
    }
    auto file = AtomicFile::create(path);
    if (!file) {
        return fail(path.string() + ": cannot write (" + file.error().message + ")");
    }
    if (auto written = file->write(packet->data, static_cast<std::size_t>(packet->size)); !written) {
        return fail(path.string() + ": cannot write (" + written.error().message + ")");
    }
    if (auto committed = file->commit(); !committed) {
        return fail(path.string() + ": cannot write (" + committed.error().message + ")");
    }
    return {};
}

} // namespace simplicia::video
