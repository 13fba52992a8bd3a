/* whitecap_shm.h: header-only reader of the whitecap shared-memory ring (clients/SHM.md).
 *
 *   wc_shm ring;
 *   if (wc_shm_open(&ring, "whitecap") != WC_SHM_OK) { fprintf(stderr, "%s\n", ring.error); ... }
 *   void *payload = malloc(wc_shm_payload_bytes(&ring));
 *   wc_shm_frame info;
 *   if (wc_shm_read(&ring, payload, &info, 1000) == WC_SHM_OK) {
 *       const float *height = wc_shm_channel(&ring, payload, "height", 0);   // [iy][ix]
 *   }
 *   wc_shm_close(&ring);
 *
 * The ring is mapped read-only: readers never write to it and never make the writer wait. Each
 * slot carries a seqlock: a copy is accepted only when the slot's sequence number is even and the
 * same before and after the copy, so a frame is never torn. Needs GCC or Clang (atomic builtins),
 * POSIX shm_open/mmap; link with -lrt on old glibc.
 */
#ifndef WHITECAP_SHM_H
#define WHITECAP_SHM_H

#include <errno.h>
#include <fcntl.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#define WC_SHM_MAGIC "WHITECAP"
#define WC_SHM_VERSION 1u
#define WC_SHM_FLAG_CLOSED 1u
#define WC_SHM_DTYPE_F32 1u

enum { WC_SHM_OK = 0, WC_SHM_EMPTY = 1, WC_SHM_BUSY = 2, WC_SHM_ERROR = -1 };

typedef struct {            /* 128 bytes at offset 0 */
    char magic[8];          /* "WHITECAP", written last */
    uint32_t version;       /* WC_SHM_VERSION */
    uint32_t header_bytes;  /* offset of slot 0 */
    uint32_t slot_count;
    uint32_t entry_count;   /* entries of the channel table */
    uint32_t size;          /* N: samples per side of every cascade */
    uint32_t cascade_count;
    uint64_t slot_bytes;    /* stride of the slots */
    uint64_t published;     /* frames published; the newest is in slot (published - 1) % slot_count */
    uint32_t sea_version;
    uint32_t flags;         /* WC_SHM_FLAG_CLOSED once the writer has shut down */
    double patches[4];      /* patch side of each cascade, m */
    uint32_t writer_pid;
    uint8_t reserved[36];
} wc_shm_header;

typedef struct {            /* 40 bytes each, from offset 128 */
    char name[12];          /* "height", "displacement", "normal", "jacobian" or "foam", NUL padded */
    uint32_t cascade;
    uint32_t components;    /* 1 or 3 floats per sample */
    uint32_t dtype;         /* WC_SHM_DTYPE_F32: little-endian float32 */
    uint64_t offset;        /* from the start of the slot */
    uint64_t nbytes;        /* size * size * components * 4 */
} wc_shm_entry;

typedef struct {            /* 64 bytes at the start of every slot */
    uint64_t seq;           /* odd while the writer fills the slot */
    uint64_t frame;         /* the service's frame index */
    double t;               /* sim time, s */
    uint32_t sea_version;
    uint32_t checksum;      /* CRC-32 (zlib's) of the slot after these 64 bytes */
    double wall_time;       /* Unix time the writer started the slot */
    uint8_t reserved[24];
} wc_shm_slot;

typedef struct {
    uint64_t frame;
    double t;
    uint32_t sea_version;
    uint32_t checksum;
    double wall_time;
    unsigned retries;       /* copies the seqlock rejected */
} wc_shm_frame;

typedef struct {
    const uint8_t *base;
    size_t length;
    const wc_shm_header *header;
    const wc_shm_entry *entries;
    char error[160];
} wc_shm;

#define WC_SHM_SLOT_HEADER ((size_t)sizeof(wc_shm_slot))

_Static_assert(sizeof(wc_shm_header) == 128, "wc_shm_header is 128 bytes");
_Static_assert(sizeof(wc_shm_entry) == 40, "wc_shm_entry is 40 bytes");
_Static_assert(sizeof(wc_shm_slot) == 64, "wc_shm_slot is 64 bytes");

static inline int wc_shm_fail(wc_shm *shm, const char *what, const char *name) {
    snprintf(shm->error, sizeof shm->error, "whitecap shm %s: %s", name, what);
    if (shm->base) munmap((void *)shm->base, shm->length);
    shm->base = NULL;
    return WC_SHM_ERROR;
}

/* Map the ring NAME ("whitecap" or "/whitecap") read-only and check its magic and version. */
static inline int wc_shm_open(wc_shm *shm, const char *name) {
    char path[256];
    struct stat st;
    memset(shm, 0, sizeof *shm);
    snprintf(path, sizeof path, "%s%s", name[0] == '/' ? "" : "/", name);
    int fd = shm_open(path, O_RDONLY, 0);
    if (fd < 0) return wc_shm_fail(shm, strerror(errno), name);
    if (fstat(fd, &st) != 0 || (size_t)st.st_size < sizeof(wc_shm_header)) {
        close(fd);
        return wc_shm_fail(shm, "too small to be a whitecap ring", name);
    }
    void *map = mmap(NULL, (size_t)st.st_size, PROT_READ, MAP_SHARED, fd, 0);
    close(fd);
    if (map == MAP_FAILED) return wc_shm_fail(shm, strerror(errno), name);
    shm->base = (const uint8_t *)map;
    shm->length = (size_t)st.st_size;
    shm->header = (const wc_shm_header *)map;
    shm->entries = (const wc_shm_entry *)(shm->base + sizeof(wc_shm_header));
    if (memcmp(shm->header->magic, WC_SHM_MAGIC, 8) != 0) return wc_shm_fail(shm, "bad magic", name);
    if (shm->header->version != WC_SHM_VERSION) return wc_shm_fail(shm, "unknown version", name);
    if (shm->header->header_bytes + shm->header->slot_count * shm->header->slot_bytes > shm->length)
        return wc_shm_fail(shm, "shorter than its header says", name);
    return WC_SHM_OK;
}

static inline void wc_shm_close(wc_shm *shm) {
    if (shm->base) munmap((void *)shm->base, shm->length);
    shm->base = NULL;
}

static inline size_t wc_shm_payload_bytes(const wc_shm *shm) {
    return (size_t)shm->header->slot_bytes - WC_SHM_SLOT_HEADER;
}

static inline uint64_t wc_shm_published(const wc_shm *shm) {
    return __atomic_load_n(&shm->header->published, __ATOMIC_ACQUIRE);
}

static inline int wc_shm_writer_closed(const wc_shm *shm) {
    return (__atomic_load_n(&shm->header->flags, __ATOMIC_ACQUIRE) & WC_SHM_FLAG_CLOSED) != 0;
}

static inline const wc_shm_entry *wc_shm_find(const wc_shm *shm, const char *channel, uint32_t cascade) {
    for (uint32_t i = 0; i < shm->header->entry_count; ++i) {
        const wc_shm_entry *e = &shm->entries[i];
        if (e->cascade == cascade && strncmp(e->name, channel, sizeof e->name) == 0) return e;
    }
    return NULL;
}

/* Copy the newest frame's payload (wc_shm_payload_bytes) into dst. WC_SHM_EMPTY before the first
 * frame; WC_SHM_BUSY when max_tries copies were all torn (the writer lapped the reader each time). */
static inline int wc_shm_read(const wc_shm *shm, void *dst, wc_shm_frame *info, unsigned max_tries) {
    for (unsigned tries = 0; tries < max_tries; ++tries) {
        uint64_t published = wc_shm_published(shm);
        if (published == 0) return WC_SHM_EMPTY;
        const uint8_t *slot = shm->base + shm->header->header_bytes +
                              ((published - 1) % shm->header->slot_count) * shm->header->slot_bytes;
        const wc_shm_slot *head = (const wc_shm_slot *)slot;
        uint64_t before = __atomic_load_n(&head->seq, __ATOMIC_ACQUIRE);
        if (before & 1u) continue;
        wc_shm_frame copy = {head->frame, head->t, head->sea_version, head->checksum, head->wall_time, tries};
        memcpy(dst, slot + WC_SHM_SLOT_HEADER, wc_shm_payload_bytes(shm));
        __atomic_thread_fence(__ATOMIC_ACQUIRE);
        if (__atomic_load_n(&head->seq, __ATOMIC_RELAXED) == before) {
            if (info) *info = copy;
            return WC_SHM_OK;
        }
    }
    return WC_SHM_BUSY;
}

/* The samples of one channel inside a payload copied by wc_shm_read, or NULL. */
static inline const float *wc_shm_channel(const wc_shm *shm, const void *payload, const char *channel,
                                          uint32_t cascade) {
    const wc_shm_entry *e = wc_shm_find(shm, channel, cascade);
    return e ? (const float *)((const uint8_t *)payload + (e->offset - WC_SHM_SLOT_HEADER)) : NULL;
}

/* zlib's CRC-32 (slicing by 4; little-endian hosts, like the ring), to check a payload against
 * wc_shm_frame.checksum. */
static inline uint32_t wc_shm_crc32(const void *data, size_t n) {
    static uint32_t table[4][256];
    static int ready = 0;
    if (!ready) { /* a benign race: every thread computes the same table */
        for (uint32_t i = 0; i < 256; ++i) {
            uint32_t c = i;
            for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            table[0][i] = c;
        }
        for (uint32_t i = 0; i < 256; ++i)
            for (int k = 1; k < 4; ++k) table[k][i] = (table[k - 1][i] >> 8) ^ table[0][table[k - 1][i] & 0xFFu];
        ready = 1;
    }
    const uint8_t *p = (const uint8_t *)data;
    uint32_t crc = 0xFFFFFFFFu;
    for (; n >= 4; p += 4, n -= 4) {
        uint32_t word;
        memcpy(&word, p, 4);
        crc ^= word;
        crc = table[3][crc & 0xFFu] ^ table[2][(crc >> 8) & 0xFFu] ^ table[1][(crc >> 16) & 0xFFu] ^
              table[0][crc >> 24];
    }
    while (n--) crc = table[0][(crc ^ *p++) & 0xFFu] ^ (crc >> 8);
    return crc ^ 0xFFFFFFFFu;
}

#endif /* WHITECAP_SHM_H */
