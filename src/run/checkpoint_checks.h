/* checkpoint_checks.h -- owns what a restored checkpoint field must satisfy
 * before the engine uses it (checkpoint.c's tables name one check per
 * saved field; private to src/run/checkpoint*.c).
 *
 * A checksum is not validation: a checkpoint is a file on disk, and every
 * field is checked against the scene built from its parameters and against
 * the state's own invariants: counts not negative, bounded by the scene and
 * by the bytes left in the file (before anything is allocated for them),
 * indices inside the scene, times and forces finite, dt the scene's, t
 * before t_end, flags 0 or 1, modes and kinds among their values, the
 * bond table's breaks consistent with its log, the contact list sorted and
 * its offsets exact, strings terminated, stream names the run's own.
 *
 * A check gets the field's restored bytes (in place: the owner's member, or
 * the array it points to) and returns 0, or 1 with the reason in c->why
 * (checkpoint.c puts the field's name before it).
 */
#ifndef SNOWDEM_CHECKPOINT_CHECKS_H
#define SNOWDEM_CHECKPOINT_CHECKS_H

#include <stddef.h>

#include "run/checkpoint.h"

typedef struct {
    const Sim *s;           /* the state being restored: the scene as built, the fields restored so far */
    const RunStreams *st;   /* the run's output state, NULL while the Sim is restored */
    const void *owner;      /* the struct the field belongs to */
    size_t left;            /* payload bytes after the field's record */
    char *why;
    size_t len;
} CkCtx;

/* data: the member (n = 1) or the array of n elements. */
typedef int (*CkCheck)(const CkCtx *c, const void *data, long n);

/* A grain 10 km from the column is no state a run reaches, and the cell
 * index of a coordinate within it fits an int at any grain size. */
#define CK_MAX_COORD_M 1e4
/* Grains of a PST move at metres per second (the elastic waves at hundreds);
 * a saved speed beyond this is no state a run reaches. */
#define CK_MAX_SPEED_MPS 1e4
/* Potential contacts per grain, at most (a disc has a few neighbours; a
 * count beyond this is not a contact list). */
#define CK_MAX_CONTACTS_PER_GRAIN 32

/* ---- values ---- */
int ck_finite(const CkCtx *c, const void *data, long n);        /* doubles, finite */
int ck_measure(const CkCtx *c, const void *data, long n);       /* doubles, finite or NaN (not measured yet) */
int ck_nonneg(const CkCtx *c, const void *data, long n);        /* doubles, finite and >= 0 */
int ck_flag(const CkCtx *c, const void *data, long n);          /* ints, 0 or 1 */
int ck_time(const CkCtx *c, const void *data, long n);          /* Sim.t */
int ck_step(const CkCtx *c, const void *data, long n);          /* Sim.step */
int ck_gravity_x(const CkCtx *c, const void *data, long n);     /* Sim.gx: the scene's, after settling */
int ck_gravity_y(const CkCtx *c, const void *data, long n);
int ck_damping(const CkCtx *c, const void *data, long n);       /* Sim.local_damping: run.damping */
int ck_rebuilds(const CkCtx *c, const void *data, long n);      /* Sim.n_rebuilds */
int ck_energy(const CkCtx *c, const void *data, long n);        /* Sim.energy */
int ck_timers(const CkCtx *c, const void *data, long n);        /* Sim.timer */
int ck_saw_tip(const CkCtx *c, const void *data, long n);       /* Saw.x_tip */
int ck_saw_stop(const CkCtx *c, const void *data, long n);      /* Saw.x_stop: a position, or inf (no stop) */
int ck_next_cut(const CkCtx *c, const void *data, long n);      /* Saw.next_cut */
int ck_n_broken(const CkCtx *c, const void *data, long n);      /* Bonds.n_broken: the broken bonds by kind */
int ck_n_log(const CkCtx *c, const void *data, long n);         /* Bonds.n_log: one entry per broken bond */
int ck_n_contacts(const CkCtx *c, const void *data, long n);    /* Contacts.n */
int ck_n_contig(const CkCtx *c, const void *data, long n);      /* Insitu.n_contig */
int ck_log_seen(const CkCtx *c, const void *data, long n);      /* Insitu.log_seen */
int ck_rise_max(const CkCtx *c, const void *data, long n);      /* Insitu.rise_max: -inf before any */
int ck_n_samples(const CkCtx *c, const void *data, long n);     /* Series.n */
int ck_n_points(const CkCtx *c, const void *data, long n);      /* Points.n */
int ck_next_snap(const CkCtx *c, const void *data, long n);     /* Frames.next_snap: the snapshots done up to t */
int ck_next_vtk(const CkCtx *c, const void *data, long n);      /* Frames.next_vtk: the listed dumps done up to t */
int ck_next_tick(const CkCtx *c, const void *data, long n);     /* Frames.next_tick: the interval's dumps done up to t */
int ck_taken(const CkCtx *c, const void *data, long n);         /* Frames.taken: a set of frame events */
int ck_slab_broken_seen(const CkCtx *c, const void *data, long n); /* Frames.slab_broken_seen */
int ck_next_hold(const CkCtx *c, const void *data, long n);     /* Frames.next_hold: inf, or within a period of t */
int ck_n_frames(const CkCtx *c, const void *data, long n);      /* Frames.n */
int ck_frame_records(const CkCtx *c, const void *data, long n); /* Frames.rec: the first n records */
int ck_hold_time(const CkCtx *c, const void *data, long n);     /* FrameHold.t: up to t */
/* A FrameHold's arrays, checked as ck_coords, ck_speeds, ck_finite, ck_flags8 when it is valid. */
int ck_hold_coords(const CkCtx *c, const void *data, long n);
int ck_hold_speeds(const CkCtx *c, const void *data, long n);
int ck_hold_finite(const CkCtx *c, const void *data, long n);
int ck_hold_flags(const CkCtx *c, const void *data, long n);
int ck_hold_step(const CkCtx *c, const void *data, long n);     /* FrameHold.step: up to the state's */
int ck_hold_modes(const CkCtx *c, const void *data, long n);    /* FrameHold.mode, against its intact flags */
int ck_next_out(const CkCtx *c, const void *data, long n);      /* RunStreams.next_out */
int ck_step0(const CkCtx *c, const void *data, long n);         /* RunStreams.step0, and t against the steps */
int ck_every(const CkCtx *c, const void *data, long n);         /* RunStreams.checkpoint_every */
int ck_next_checkpoint(const CkCtx *c, const void *data, long n); /* RunStreams.next_checkpoint */
int ck_scene(const CkCtx *c, const void *data, long n);         /* RunStreams.scene: a terminated string */

/* ---- arrays ---- */
int ck_coords(const CkCtx *c, const void *data, long n);        /* doubles, finite, |x| <= CK_MAX_COORD_M */
int ck_speeds(const CkCtx *c, const void *data, long n);        /* doubles, finite, |v| <= CK_MAX_SPEED_MPS */
int ck_flags8(const CkCtx *c, const void *data, long n);        /* bytes, 0 or 1 */
int ck_bond_modes(const CkCtx *c, const void *data, long n);    /* Bonds.mode: none while intact, a break mode after */
int ck_handovers(const CkCtx *c, const void *data, long n);     /* Bonds.handover: 0, or 1 on a broken bond */
int ck_break_log(const CkCtx *c, const void *data, long n);     /* Bonds.log: each entry a broken bond as it broke */
int ck_contact_i(const CkCtx *c, const void *data, long n);     /* Contacts.i: grains, ascending */
int ck_contact_j(const CkCtx *c, const void *data, long n);     /* Contacts.j: i < j < n grains, pairs sorted */
int ck_contact_first(const CkCtx *c, const void *data, long n); /* Contacts.first: the offsets of i */

/* A stream's saved mark: its name and offset (checkpoint.c's CheckpointStream). */
int ck_stream_mark(const CkCtx *c, const CheckpointStream *m, const char *name, int required);

#endif
