// How the face tracker's defaults were chosen (docs/faces.md, "Tracking footage"): its errors on the tests' synthetic
// still and moving footage (tests/faces/tracking_footage.h) for a grid of filter parameters and fits a frame.
// usage: simplicia_bench_tracker_defaults [FITS:MINCUTOFF:BETA:DCUTOFF ...] (from anywhere; the portraits are found in
// the source tree). Without arguments, the whole grid; with them, those settings only.
#include "faces/face_tracker.h"
#include "faces/tracking_footage.h" // tests/faces

#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv)
{
    using namespace simplicia::faces;
    auto detector = LandmarkDetector::load(modelPath());
    if (!detector) {
        std::fprintf(stderr, "%s\n", detector.error().message.c_str());
        return 2;
    }
    test::FootageMaker subject = test::trackingSubject(*detector, SIMPLICIA_SOURCE_DIR);
    const test::Footage still = test::stillFootage(subject);
    const test::Footage moving = test::movingFootage(subject);
    std::printf("fits,minCutoff,beta,dCutoff,still jitter px,still rms px,moving rms px\n");
    if (argc > 1) {
        for (int a = 1; a < argc; ++a) {
            int fits = 5;
            double minCutoff = 0.5, beta = 0.8, dCutoff = 1.0;
            if (std::sscanf(argv[a], "%d:%lf:%lf:%lf", &fits, &minCutoff, &beta, &dCutoff) != 4) {
                std::fprintf(stderr, "%s: expected FITS:MINCUTOFF:BETA:DCUTOFF, such as 5:0.5:0.8:1\n", argv[a]);
                return 2;
            }
            TrackOptions o;
            o.fits = fits;
            o.filter = OneEuroParams{minCutoff, beta, dCutoff};
            const test::TrackErrors s = test::trackFootage(*detector, still, o);
            const test::TrackErrors m = test::trackFootage(*detector, moving, o);
            std::printf("%d,%.2f,%.2f,%.2f,%.3f,%.3f,%.3f\n", fits, minCutoff, beta, dCutoff, s.jitter, s.rms, m.rms);
        }
        return 0;
    }
    for (const int fits : {1, 3, 5}) {
        TrackOptions raw = test::unfiltered();
        raw.fits = fits;
        const test::TrackErrors rs = test::trackFootage(*detector, still, raw);
        const test::TrackErrors rm = test::trackFootage(*detector, moving, raw);
        std::printf("%d,unfiltered,,,%.3f,%.3f,%.3f\n", fits, rs.jitter, rs.rms, rm.rms);
        for (const double minCutoff : {0.3, 0.5, 1.0, 2.0}) {
            for (const double beta : {0.1, 0.4, 0.8, 1.5}) {
                TrackOptions o;
                o.fits = fits;
                o.filter = OneEuroParams{minCutoff, beta, 1.0};
                const test::TrackErrors s = test::trackFootage(*detector, still, o);
                const test::TrackErrors m = test::trackFootage(*detector, moving, o);
                std::printf("%d,%.1f,%.1f,1.0,%.3f,%.3f,%.3f\n", fits, minCutoff, beta, s.jitter, s.rms, m.rms);
            }
        }
    }
    return 0;
}
