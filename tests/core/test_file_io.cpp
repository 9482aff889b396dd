// Files in and out (core/file_io.h, core/image_signature.h): atomic writes, the bounded reader's refusals (a
// device, a named pipe, a folder, a file over its bound) without blocking, pipes when asked for, the stderr capture,
// and image formats told by their signatures.
#include "core/file_io.h"
#include "core/image_signature.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

using namespace simplicia;
namespace fs = std::filesystem;
using namespace std::string_literals;

namespace {

fs::path outDir()
{
    fs::path d = fs::path(SIMPLICIA_TEST_OUTPUT_DIR) / "file_io";
    fs::create_directories(d);
    return d;
}

std::string slurp(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void spit(const fs::path& p, const std::string& text)
{
    std::ofstream(p, std::ios::binary) << text;
}

} // namespace

TEST(AtomicFile, TargetAppearsOnlyOnCommit)
{
    const fs::path target = outDir() / "commit.txt";
    spit(target, "old");
    {
        auto file = AtomicFile::create(target);
        ASSERT_TRUE(file) << file.error().message;
        EXPECT_EQ(file->temporary(), tempPathFor(target));
        ASSERT_TRUE(file->write("new "));
        ASSERT_TRUE(file->write("text"));
        EXPECT_EQ(slurp(target), "old"); // untouched until the commit
        EXPECT_TRUE(fs::exists(file->temporary()));
        auto committed = file->commit();
        ASSERT_TRUE(committed) << committed.error().message;
    }
    EXPECT_EQ(slurp(target), "new text");
    EXPECT_FALSE(fs::exists(tempPathFor(target)));
}

TEST(AtomicFile, DestroyedWithoutCommitLeavesNothing)
{
    const fs::path target = outDir() / "abandoned.txt";
    fs::remove(target);
    {
        auto file = AtomicFile::create(target);
        ASSERT_TRUE(file);
        ASSERT_TRUE(file->write("half"));
    }
    EXPECT_FALSE(fs::exists(target));
    EXPECT_FALSE(fs::exists(tempPathFor(target)));
    // A move hands the temporary over: the moved-from file does not remove it, the new owner does.
    auto first = AtomicFile::create(target);
    ASSERT_TRUE(first);
    AtomicFile second = std::move(*first);
    *first = AtomicFile(std::move(second));
    EXPECT_TRUE(fs::exists(tempPathFor(target)));
    first->abandon();
    EXPECT_FALSE(fs::exists(tempPathFor(target)));
}

TEST(AtomicFile, ByNameWritersAndPermissions)
{
    // A library that opens the temporary by name (an encoder) fills it; commit() still syncs and renames it.
    const fs::path target = outDir() / "by_name.bin";
    spit(target, "old");
    ::chmod(target.c_str(), 0600);
    auto file = AtomicFile::create(target);
    ASSERT_TRUE(file);
    std::FILE* f = std::fopen(file->temporary().c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fputs("encoded", f);
    std::fclose(f);
    ASSERT_TRUE(file->commit());
    EXPECT_EQ(slurp(target), "encoded");
    struct stat st {};
    ASSERT_EQ(::stat(target.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0600u); // the replaced file's permissions are kept
}

TEST(AtomicFile, CreateInMissingFolderFailsWithStep)
{
    auto file = AtomicFile::create(outDir() / "no such folder" / "x.txt");
    ASSERT_FALSE(file);
    EXPECT_EQ(file.error().message, "create: No such file or directory");
}

TEST(AtomicFile, StaleTemporariesOfDeadProcessesAreRemoved)
{
    const fs::path dir = outDir() / "stale";
    fs::remove_all(dir);
    fs::create_directories(dir);
    long pid = 0;
    EXPECT_TRUE(parseTemporaryName(".out.simplicia-tmp-1234.png", pid));
    EXPECT_EQ(pid, 1234);
    EXPECT_FALSE(parseTemporaryName("out.simplicia-tmp-1234.png", pid));
    EXPECT_FALSE(parseTemporaryName(".out.simplicia-tmp-12x.png", pid));
    // A pid beyond pid_max cannot be alive; our own temporary is kept.
    spit(dir / ".gone.simplicia-tmp-99999999.png", "x");
    spit(dir / tempPathFor("mine.png").filename(), "x");
    spit(dir / "keep.png", "x");
    EXPECT_EQ(removeStaleTemporaries(dir), 1);
    EXPECT_FALSE(fs::exists(dir / ".gone.simplicia-tmp-99999999.png"));
    EXPECT_TRUE(fs::exists(dir / tempPathFor("mine.png").filename()));
    EXPECT_TRUE(fs::exists(dir / "keep.png"));
}

TEST(InputFile, RefusesWhatIsNotARegularFileWithoutBlocking)
{
    auto device = InputFile::open("/dev/zero", kImageInput);
    ASSERT_FALSE(device);
    EXPECT_EQ(device.error().message, "/dev/zero: cannot read image (it is a device, not a regular file)");

    // A FIFO with no writer: a plain open() would wait for one for ever.
    const fs::path fifo = outDir() / "fifo.simplicia.json";
    fs::remove(fifo);
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    auto pipe = InputFile::open(fifo, kProjectInput);
    ASSERT_FALSE(pipe);
    EXPECT_EQ(pipe.error().message,
              fifo.string() + ": cannot read project file (it is a named pipe, not a regular file)");
    fs::remove(fifo);

    auto folder = InputFile::open(outDir(), kProjectInput);
    ASSERT_FALSE(folder);
    EXPECT_EQ(folder.error().message, outDir().string() + ": cannot read project file (it is a folder)");

    auto missing = InputFile::open(outDir() / "missing.json", kProjectInput);
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.error().message,
              (outDir() / "missing.json").string() + ": cannot read project file (No such file or directory)");
}

TEST(InputFile, BoundsTheSizeBeforeReading)
{
    // 3 GiB of nothing (sparse: no disk space used), over the project bound of 256 MiB.
    const fs::path big = outDir() / "big.simplicia.json";
    spit(big, "");
    fs::resize_file(big, 3 * kGiB);
    auto file = InputFile::open(big, kProjectInput);
    ASSERT_FALSE(file);
    EXPECT_EQ(file.error().message,
              big.string() + ": cannot read project file (it is 3 GiB, over the limit of 256 MiB)");
    fs::remove(big);

    const fs::path small = outDir() / "small.txt";
    spit(small, "0123456789");
    const InputKind tiny{"note", 9};
    auto over = readInputFile(small, tiny);
    ASSERT_FALSE(over);
    EXPECT_EQ(over.error().message, small.string() + ": cannot read note (it is 10 bytes, over the limit of 9 bytes)");
    const InputKind enough{"note", 10};
    auto in = InputFile::open(small, enough);
    ASSERT_TRUE(in);
    EXPECT_EQ(in->size(), 10u);
    EXPECT_EQ(*in->head(4), "0123");
    EXPECT_EQ(*in->readAt(7, 10), "789");
    EXPECT_EQ(*in->readAll(), "0123456789"); // from the start, after head()
}

TEST(InputFile, ReadsAPipeWhenAskedFor)
{
    const fs::path fifo = outDir() / "asked.fifo";
    fs::remove(fifo);
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::thread writer([&] {
        std::ofstream out(fifo, std::ios::binary);
        out << "through a pipe";
    });
    auto text = readInputFile(fifo, InputKind{"note", 100}, Streams::Accepted);
    writer.join();
    ASSERT_TRUE(text) << text.error().message;
    EXPECT_EQ(*text, "through a pipe");
    fs::remove(fifo);

    // A stream longer than the bound is refused once the bound is passed.
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::thread longWriter([&] {
        std::ofstream out(fifo, std::ios::binary);
        out << std::string(1000, 'x');
    });
    auto longText = readInputFile(fifo, InputKind{"note", 100}, Streams::Accepted);
    longWriter.join();
    ASSERT_FALSE(longText);
    EXPECT_EQ(longText.error().message, fifo.string() + ": cannot read note (larger than the limit of 100 bytes)");
    fs::remove(fifo);
}

TEST(StderrCapture, JoinsWhatALibraryPrintsIntoOneLine)
{
    StderrCapture capture;
    std::fprintf(stderr, "libpng error: Read Error\n");
    const char raw[] = "second\tline\n";
    ASSERT_EQ(::write(STDERR_FILENO, raw, sizeof raw - 1), static_cast<ssize_t>(sizeof raw - 1));
    EXPECT_EQ(capture.finish(), "libpng error: Read Error; secondline");
    EXPECT_EQ(capture.finish(), "");
}

TEST(ImageSignature, TheContentDecidesNotTheName)
{
    const std::string png = "\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR"s;
    EXPECT_EQ(detectImageFormat(png, ".png")->plugin, "png");
    EXPECT_EQ(detectImageFormat(png, ".jpg")->plugin, "png"); // a PNG named .jpg
    EXPECT_EQ(detectImageFormat(png, "")->plugin, "png");
    EXPECT_EQ(detectImageFormat("\xff\xd8\xff\xe0\0\x10JFIF"s, ".JPG")->plugin, "jpeg");
    EXPECT_EQ(detectImageFormat("v/1\x01\x02\0\0\0"s, ".exr")->plugin, "openexr");
    // Zeros after FF D8 FF are not a JPEG: libjpeg would search them all for a marker.
    EXPECT_FALSE(detectImageFormat("\xff\xd8\xff\0\0\0\0\0"s, ".jpg"));
    EXPECT_FALSE(detectImageFormat(std::string(64, '\0'), ".png"));
    EXPECT_FALSE(detectImageFormat("this is text, not a PNG\n", ".png"));
    EXPECT_FALSE(detectImageFormat("", ".png"));
}

TEST(ImageSignature, SharedSignaturesAndTarga)
{
    const std::string tiff = "II*\0\x08\0\0\0"s;
    EXPECT_EQ(detectImageFormat(tiff, ".tif")->plugin, "tiff");
    EXPECT_EQ(detectImageFormat(tiff, ".png")->plugin, "tiff");
    EXPECT_EQ(detectImageFormat(tiff, ".CR2")->plugin, "raw"); // a camera raw file is a TIFF by its first bytes
    // Targa has no signature: its extension and a plausible header admit it, nothing else does.
    std::string tga(18, '\0');
    tga[2] = 2;   // true-colour
    tga[12] = 16; // width 16
    tga[14] = 16; // height 16
    tga[16] = 24; // 24 bits a pixel
    EXPECT_EQ(detectImageFormat(tga, ".tga")->plugin, "targa");
    EXPECT_FALSE(detectImageFormat(tga, ".png"));
    tga[2] = 7; // no such image type
    EXPECT_FALSE(detectImageFormat(tga, ".tga"));
    EXPECT_EQ(imageFormatForExtension(".JPEG")->name, "JPEG");
    EXPECT_FALSE(imageFormatForExtension(".mp4"));
}
