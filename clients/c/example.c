/* whitecap_shm_example: read frames of a running `whitecap serve --shm NAME`.
 *
 *   whitecap_shm_example NAME [FRAMES]   print FRAMES new frames (default 5): index, t, height[0][0]
 *   whitecap_shm_example NAME --stress R  read the newest frame R times as fast as possible, check every
 *                                         copy's CRC-32, print a summary; exit 1 if any copy was torn
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "whitecap_shm.h"

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void pause_briefly(void) {
    struct timespec ts = {0, 200000}; /* 0.2 ms between polls for a new frame */
    nanosleep(&ts, NULL);
}

static int print_frames(const wc_shm *ring, void *payload, long count) {
    uint64_t last = 0;
    int have_last = 0;
    double deadline = now() + 30.0;
    for (long seen = 0; seen < count;) {
        wc_shm_frame info;
        if (now() > deadline) {
            fprintf(stderr, "whitecap_shm_example: no new frame for 30 s\n");
            return 1;
        }
        if (wc_shm_read(ring, payload, &info, 1000) != WC_SHM_OK || (have_last && info.frame <= last)) {
            pause_briefly();
            continue;
        }
        const float *height = wc_shm_channel(ring, payload, "height", 0);
        int ok = wc_shm_crc32(payload, wc_shm_payload_bytes(ring)) == info.checksum;
        printf("frame %llu t %.9f sea %u height00 %.9g crc %s\n", (unsigned long long)info.frame, info.t,
               info.sea_version, height ? (double)height[0] : 0.0, ok ? "ok" : "BAD");
        if (!ok) return 1;
        last = info.frame;
        have_last = 1;
        ++seen;
        deadline = now() + 30.0;
    }
    return 0;
}

static int stress(const wc_shm *ring, void *payload, long reads) {
    long torn = 0, busy = 0;
    unsigned long long retries = 0, distinct = 0, last = ~0ull;
    double copying = 0.0, checking = 0.0;
    for (long i = 0; i < reads; ++i) {
        wc_shm_frame info;
        double start = now();
        int status = wc_shm_read(ring, payload, &info, 100000);
        double copied = now();
        copying += copied - start;
        if (status == WC_SHM_EMPTY) { --i; continue; }
        if (status != WC_SHM_OK) { ++busy; continue; }
        retries += info.retries;
        if (wc_shm_crc32(payload, wc_shm_payload_bytes(ring)) != info.checksum) ++torn;
        checking += now() - copied;
        if (info.frame != last) { ++distinct; last = info.frame; }
    }
    printf("reads %ld torn %ld busy %ld retries %llu distinct %llu us_per_read %.3f us_per_crc %.3f\n", reads, torn,
           busy, retries, distinct, 1e6 * copying / (double)reads, 1e6 * checking / (double)reads);
    return torn || busy ? 1 : 0;
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: %s NAME [FRAMES | --stress READS]\n", argv[0]);
        return 2;
    }
    wc_shm ring;
    if (wc_shm_open(&ring, argv[1]) != WC_SHM_OK) {
        fprintf(stderr, "%s\n", ring.error);
        return 2;
    }
    printf("ring %s: N %u cascades %u slots %u channels %u\n", argv[1], ring.header->size,
           ring.header->cascade_count, ring.header->slot_count, ring.header->entry_count);
    void *payload = malloc(wc_shm_payload_bytes(&ring));
    if (!payload) return 2;
    int stressed = argc >= 4 && strcmp(argv[2], "--stress") == 0;
    long amount = stressed ? atol(argv[3]) : argc >= 3 ? atol(argv[2]) : 5;
    int rc = stressed ? stress(&ring, payload, amount) : print_frames(&ring, payload, amount);
    free(payload);
    wc_shm_close(&ring);
    return rc;
}
