/* checkpoint.h -- exact checkpoint and restart of a PST run.
 *
 * `pst run ... --checkpoint-every T` writes DIR/checkpoint.bin every T of
 * simulated time (and when interrupted: SIGINT, SIGTERM); `pst resume DIR`
 * continues from it.  The resumed run's outputs are bit-identical to those
 * of a run never interrupted, with any thread count (the engine's results do
 * not depend on it), less wall times.
 *
 * What is saved: the parameters (Params, raw), then every member of Sim,
 * Grains, Bonds, Contacts, Saw, Energy, the analyses (Insitu, Series), the
 * run's output state (RunStreams: what is due next, where each streamed file
 * stands), each written from ONE table of fields per struct
 * (src/run/checkpoint.c).  A member is either saved (a value, or an array
 * with its element count), or listed as rebuilt, with what rebuilds it (the
 * scene builder, step_assemble, a neighbour rebuild, ...).  Nothing is
 * random: there is no generator state to keep.
 *
 * A streamed file (timeseries.csv, markers.csv, analysis.csv) is saved as its
 * length and an FNV-1a 64 hash of its content up to there; on resume its
 * prefix is taken from the temporary file (a killed run) or the committed one
 * (an interrupted run committed its outputs), checked against the hash, and
 * writing goes on after it.  Files written once (VTK dumps, snapshots) stay
 * as they are; those due after the checkpoint are written again.
 *
 * The file: a header (magic, format version, a hash of the running binary
 * /proc/self/exe, payload length and FNV-1a 64 checksum) and the payload, a
 * sequence of records "name, size, bytes" in table order.  A checkpoint of
 * another binary (another build: struct layouts may differ), a corrupted or
 * a truncated one is refused with a message (pst resume exits 2).  Written
 * atomically (temporary, fsync, rename).
 */
#ifndef SNOWDEM_CHECKPOINT_H
#define SNOWDEM_CHECKPOINT_H

#include <stddef.h>
#include <stdint.h>

#include "run/streams.h"

#define CHECKPOINT_FILE "checkpoint.bin"

/* DIR/checkpoint.bin of the current state; 0 on success (else a message on stderr). */
int checkpoint_write(const char *dir, const Sim *s, RunStreams *st);

/* Where a streamed file stood at the checkpoint (its record in the file). */
typedef struct {
    int64_t offset;         /* bytes written; -1: not open */
    uint64_t hash;          /* FNV-1a 64 of those bytes */
    char name[256];         /* the file's name in the run directory */
} CheckpointStream;

#define CK_MAX_STREAMS 8

/* A checkpoint read and verified (header, binary, checksum), in memory, and
 * while it is restored the streams to reopen once every field is checked. */
typedef struct {
    unsigned char *data;
    size_t len, pos;
    char path[4200];        /* DIR/checkpoint.bin, for messages */
    CheckpointStream stream[CK_MAX_STREAMS];
    AtomicFile *stream_file[CK_MAX_STREAMS];
    int n_stream;
} Checkpoint;

/* DIR/checkpoint.bin into ck: its header's lengths against the file's size
 * (before anything is allocated), magic, version, binary, checksum; nonzero
 * with a message in err (refused). */
int checkpoint_load(const char *dir, Checkpoint *ck, char *err, size_t errlen);
/* Its parameters (the run's own, --set included), validated as a scene's
 * (params_validate); nonzero with the message. */
int checkpoint_params(Checkpoint *ck, Params *p, char *err, size_t errlen);
/* After run_prepare on those parameters: every saved member checked
 * (checkpoint_checks.h) and restored into s and st, the rebuilt ones
 * rebuilt, then the streamed files verified and reopened in DIR after their
 * saved prefix.  1 with a message in err when the checkpoint is refused
 * (nothing in DIR changed), -1 when the disk fails. */
int checkpoint_restore(Checkpoint *ck, Sim *s, RunStreams *st, const char *dir, char *err, size_t errlen);
void checkpoint_free(Checkpoint *ck);

/* The payload of the current state (malloc'd, *len bytes): for tests that
 * compare a resumed state with an uninterrupted one, field by field. */
unsigned char *checkpoint_payload(const Sim *s, RunStreams *st, size_t *len);

/* Compares DIR_A's and DIR_B's checkpoints field by field, except the
 * fields named in skip (NULL-terminated, e.g. "sim.timer"): 0 equal, 1 with
 * the first differing field named in diff, -1 when one cannot be read.
 * With SNOWDEM_KEEP_FINAL_CHECKPOINT=1 in its environment a finished run
 * writes (and keeps) a checkpoint of its final state, for this comparison. */
int checkpoint_compare(const char *dir_a, const char *dir_b, const char *const *skip, char *diff, size_t len);

/* The file: this header, then the parameters (params_len bytes), then the
 * payload (payload_len bytes of records: uint32 name length, the name,
 * uint64 size, the bytes). */
typedef struct {
    char magic[16];
    uint32_t version, pad;
    uint64_t binary;        /* FNV-1a 64 of /proc/self/exe */
    uint64_t params_len, payload_len;
    uint64_t checksum;      /* FNV-1a 64 of the parameters and the payload */
} CheckpointHeader;

/* For tests and the fuzz harness, which edit checkpoint images (a file's
 * bytes, in memory): the offset in img of record NAME's bytes (e.g.
 * "sim.b.i") and their size, or -1; and the header made to match the image
 * (a checksum is not validation: the reader must refuse an edited image that
 * has a right checksum): the checksum, the binary's hash (this program's),
 * the payload length (from the image's length). */
long checkpoint_image_field(const unsigned char *img, size_t len, const char *name, uint64_t *size);
enum { CK_SEAL_CHECKSUM = 1, CK_SEAL_BINARY = 2, CK_SEAL_LENGTH = 4 };
void checkpoint_image_seal(unsigned char *img, size_t len, int what);

/* The tables, for the test that every member of every struct is listed. */
typedef struct {
    const char *name;       /* member */
    size_t offset, size;    /* in its struct */
} CheckpointMember;
typedef struct {
    const char *name;       /* struct */
    size_t size;
    int n;
    CheckpointMember member[64];
} CheckpointLayout;
int checkpoint_layouts(CheckpointLayout *out, int max);

#endif
