/* checkpoint.c -- see checkpoint.h.
 *
 * Every struct of the state has one table below: each member is saved
 * (CK_VAL: its bytes; CK_ARR: the array it points to, with a count; CK_SUB:
 * a nested struct with its own table; CK_FILE: a streamed file's length and
 * hash), checked (CK_SAME, CK_SAME_ARR: built again from the parameters and
 * compared), or rebuilt (CK_NOT, with what rebuilds it).  A member added to
 * a struct and not to its table fails tests/test_checkpoint.c's layout test;
 * a member listed but handled wrongly fails its resume-equals-uninterrupted
 * tests.  CK_CALL entries run at their place when restoring (reserving the
 * capacity of grown arrays before they are read, rebuilding derived lists
 * after).  Tables list counts before the arrays they size: restoring goes in
 * order.
 *
 * Restoring trusts nothing of the file (checkpoint_checks.h): the header's
 * lengths are compared with the file's size before anything is allocated,
 * the parameters are validated as a scene's would be, every saved value and
 * array passes its table entry's check right after it is read (a count
 * before the capacity it sizes is reserved), the scene's own members must
 * equal the scene built from the parameters, and the streamed files are
 * checked whole (names, lengths, hashes) before any of them is reopened, so
 * that a refused checkpoint leaves the run directory as it was.
 */
#include "run/checkpoint.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"
#include "core/grains.h"
#include "core/params.h"
#include "engine/step.h"
#include "neigh/neigh.h"
#include "run/checkpoint_checks.h"

#define CK_MAGIC "snowdem checkpt\n" /* 16 bytes */
#define CK_VERSION 1u
#define FNV_OFFSET 0xcbf29ce484222325ULL
#define CK_ANALYSIS_STREAM "analysis.csv" /* Series.out (series_open) */

enum { CK_VALUE, CK_SAME_VALUE, CK_ARRAY, CK_SAME_ARRAY, CK_STRUCT, CK_STREAM, CK_REBUILT, CK_HOOK };
/* An array of structs (CK_ARRAY with sub set) is written element by element
 * through the element's own table, packed: padding bytes, whose content is
 * whatever the allocator left, never reach the file. */

typedef struct CkTable CkTable;
typedef long (*CkCount)(const void *owner, const Sim *s);
typedef void (*CkHook)(void *owner, Sim *s);

typedef struct {
    const char *name;
    size_t off, size;
    int kind;
    size_t elem;            /* CK_ARRAY: element size */
    CkCount count;          /* CK_ARRAY: element count; CK_STREAM: nonzero when the run has the stream open */
    const CkTable *sub;     /* CK_STRUCT */
    CkHook hook;            /* CK_HOOK */
    const char *why;        /* CK_REBUILT: what rebuilds it; CK_STREAM: the file's name */
    CkCheck check;          /* CK_VALUE, CK_ARRAY: what the restored bytes must satisfy */
} CkField;

struct CkTable {
    const char *name;
    size_t size;
    const CkField *f;
    int n;
};

#define MSIZE(S, m) sizeof(((S *)0)->m)
#define ELEM(S, m) sizeof(*((S *)0)->m)
#define CK_VAL(S, m, chk) { #m, offsetof(S, m), MSIZE(S, m), CK_VALUE, 0, NULL, NULL, NULL, NULL, chk }
#define CK_SAME(S, m) { #m, offsetof(S, m), MSIZE(S, m), CK_SAME_VALUE, 0, NULL, NULL, NULL, NULL, NULL }
#define CK_ARR(S, m, cnt, chk) { #m, offsetof(S, m), MSIZE(S, m), CK_ARRAY, ELEM(S, m), cnt, NULL, NULL, NULL, chk }
#define CK_SAME_ARR(S, m, cnt) { #m, offsetof(S, m), MSIZE(S, m), CK_SAME_ARRAY, ELEM(S, m), cnt, NULL, NULL, NULL, NULL }
#define CK_ARRS(S, m, cnt, tab, chk) { #m, offsetof(S, m), MSIZE(S, m), CK_ARRAY, ELEM(S, m), cnt, &tab, NULL, NULL, chk }
#define CK_SUB(S, m, tab) { #m, offsetof(S, m), MSIZE(S, m), CK_STRUCT, 0, NULL, &tab, NULL, NULL, NULL }
#define CK_FILE(S, m, file, open) { #m, offsetof(S, m), MSIZE(S, m), CK_STREAM, 0, open, NULL, NULL, file, NULL }
#define CK_NOT(S, m, why) { #m, offsetof(S, m), MSIZE(S, m), CK_REBUILT, 0, NULL, NULL, NULL, why, NULL }
#define CK_CALL(fn) { #fn, 0, 0, CK_HOOK, 0, NULL, NULL, fn, NULL, NULL }
#define CK_TABLE(S, fields) { #S, sizeof(S), fields, (int)(sizeof fields / sizeof fields[0]) }

/* ---- counts and hooks --------------------------------------------------------- */

static long n_grains(const void *o, const Sim *s) { (void)o; return s->g.n; }
static long n_grains_plus1(const void *o, const Sim *s) { (void)o; return s->g.n + 1L; }
static long n_bonds(const void *o, const Sim *s) { (void)s; return ((const Bonds *)o)->n; }
static long n_breaks(const void *o, const Sim *s) { (void)s; return ((const Bonds *)o)->n_log; }
static long n_contacts(const void *o, const Sim *s) { (void)s; return ((const Contacts *)o)->n; }
static long n_cuts(const void *o, const Sim *s) { (void)s; return ((const Saw *)o)->n_cut; }
static long n_blade(const void *o, const Sim *s) { return ((const Saw *)o)->ft ? s->g.n : 0; }
static long n_forms(const void *o, const Sim *s) { (void)s; return ((const Insitu *)o)->n_forms; }
static long n_stress(const void *o, const Sim *s) { return ((const Insitu *)o)->sxx ? s->g.n : 0; }
static long n_points(const void *o, const Sim *s) { (void)s; return ((const Points *)o)->n; }
/* streams the run has open: its own two always, analysis.csv with the analyses */
static long always(const void *o, const Sim *s) { (void)o; (void)s; return 1; }
static long with_analyses(const void *o, const Sim *s) { (void)o; return s->p.analysis_crack || s->p.analysis_stress || s->p.analysis_arrest || s->p.analysis_beam; }

static void reserve_contacts(void *o, Sim *s) { contacts_reserve(o, ((Contacts *)o)->n, s->g.n); }
static void rebuild_contact_incidence(void *o, Sim *s)
{
    Contacts *c = o;
    incidence_build(&c->inc, s->g.n, c->n, c->i, c->j);
}
/* *p, an array of *cap elements of elem bytes, grown to hold n (capacity n). */
static void grow(void **p, int *cap, int n, size_t elem)
{
    if (n <= *cap) return;
    *cap = n;
    *p = dem_realloc(*p, (size_t)n * elem);
}
static void reserve_breaks(void *o, Sim *s)
{
    (void)s;
    Bonds *b = o;
    grow((void **)&b->log, &b->cap_log, b->n_log, sizeof *b->log);
}
static void reserve_points(void *o, Sim *s)
{
    (void)s;
    Points *p = o;
    int cap = p->cap; /* t and x share the capacity */
    grow((void **)&p->t, &cap, p->n, sizeof *p->t);
    grow((void **)&p->x, &p->cap, p->n, sizeof *p->x);
}

/* ---- the tables ------------------------------------------------------------------ */

static const CkField GRAINS_F[] = {
    CK_SAME(Grains, n), CK_SAME(Grains, n_mobile),
    CK_ARR(Grains, x, n_grains, ck_coords), CK_ARR(Grains, y, n_grains, ck_coords),
    CK_ARR(Grains, vx, n_grains, ck_speeds), CK_ARR(Grains, vy, n_grains, ck_speeds),
    CK_ARR(Grains, th, n_grains, ck_finite), CK_ARR(Grains, om, n_grains, ck_finite),
    CK_ARR(Grains, fx, n_grains, ck_finite), CK_ARR(Grains, fy, n_grains, ck_finite),
    CK_ARR(Grains, tq, n_grains, ck_finite),
    CK_SAME_ARR(Grains, r, n_grains), CK_SAME_ARR(Grains, m, n_grains), CK_SAME_ARR(Grains, inv_m, n_grains),
    CK_SAME_ARR(Grains, moi, n_grains), CK_SAME_ARR(Grains, inv_moi, n_grains),
    CK_ARR(Grains, x_ref, n_grains, ck_coords), CK_ARR(Grains, y_ref, n_grains, ck_coords),
    CK_ARR(Grains, x_build, n_grains, ck_coords), CK_ARR(Grains, y_build, n_grains, ck_coords),
    CK_SAME_ARR(Grains, layer, n_grains),
};
static const CkTable GRAINS_T = CK_TABLE(Grains, GRAINS_F);

static const CkField BREAK_F[] = {
    CK_VAL(BreakEvent, t, NULL), CK_VAL(BreakEvent, x, NULL), CK_VAL(BreakEvent, y, NULL),
    CK_VAL(BreakEvent, bond, NULL), CK_VAL(BreakEvent, i, NULL), CK_VAL(BreakEvent, j, NULL),
    CK_VAL(BreakEvent, mode, NULL), CK_VAL(BreakEvent, kind, NULL),
}; /* checked whole: ck_break_log */
static const CkTable BREAK_T = CK_TABLE(BreakEvent, BREAK_F);

static const CkField BONDS_F[] = {
    CK_SAME(Bonds, n), CK_SAME(Bonds, n_stable),
    CK_SAME_ARR(Bonds, i, n_bonds), CK_SAME_ARR(Bonds, j, n_bonds), CK_SAME_ARR(Bonds, kind, n_bonds),
    CK_ARR(Bonds, intact, n_bonds, ck_flags8), CK_ARR(Bonds, mode, n_bonds, ck_bond_modes),
    CK_ARR(Bonds, handover, n_bonds, ck_handovers), CK_SAME_ARR(Bonds, L0, n_bonds),
    CK_ARR(Bonds, fn, n_bonds, ck_finite), CK_ARR(Bonds, fs, n_bonds, ck_finite),
    CK_ARR(Bonds, mom, n_bonds, ck_finite), CK_ARR(Bonds, cfs, n_bonds, ck_finite),
    CK_ARR(Bonds, umax, n_bonds, ck_nonneg), CK_ARR(Bonds, t_break, n_bonds, ck_finite),
    CK_ARR(Bonds, diss, n_bonds, ck_finite), CK_ARR(Bonds, fdp, n_bonds, ck_finite),
    CK_ARR(Bonds, px, n_bonds, ck_finite), CK_ARR(Bonds, py, n_bonds, ck_finite),
    CK_ARR(Bonds, ti, n_bonds, ck_finite), CK_ARR(Bonds, tj, n_bonds, ck_finite),
    CK_NOT(Bonds, lane, "bonds_prepare (step_assemble), from intact and kind"),
    CK_NOT(Bonds, cdamp, "bonds_prepare (step_assemble), from the masses and the contact law"),
    CK_NOT(Bonds, cap_prep, "bonds_prepare: this process's allocation"),
    CK_NOT(Bonds, inc, "bonds_finalize at the scene build (the bond topology never changes)"),
    CK_SAME(Bonds, kp), CK_VAL(Bonds, n_broken, ck_n_broken), CK_VAL(Bonds, n_log, ck_n_log), CK_CALL(reserve_breaks),
    CK_ARRS(Bonds, log, n_breaks, BREAK_T, ck_break_log),
    CK_NOT(Bonds, cap_log, "reserve_breaks: this process's allocation"),
};
static const CkTable BONDS_T = CK_TABLE(Bonds, BONDS_F);

static const CkField CONTACTS_F[] = {
    CK_VAL(Contacts, n, ck_n_contacts), CK_CALL(reserve_contacts),
    CK_NOT(Contacts, cap, "contacts_reserve: this process's allocation"),
    CK_ARR(Contacts, i, n_contacts, ck_contact_i), CK_ARR(Contacts, j, n_contacts, ck_contact_j),
    CK_ARR(Contacts, ft, n_contacts, ck_finite), CK_ARR(Contacts, px, n_contacts, ck_finite),
    CK_ARR(Contacts, py, n_contacts, ck_finite), CK_ARR(Contacts, ti, n_contacts, ck_finite),
    CK_ARR(Contacts, tj, n_contacts, ck_finite), CK_ARR(Contacts, first, n_grains_plus1, ck_contact_first),
    CK_ARR(Contacts, diss, n_contacts, ck_finite), CK_ARR(Contacts, fdp, n_contacts, ck_finite),
    CK_NOT(Contacts, inc, "rebuild_contact_incidence, from i and j"), CK_CALL(rebuild_contact_incidence),
    CK_NOT(Contacts, tmp, "scratch of a neighbour rebuild"), CK_NOT(Contacts, tmp_n, "scratch of a neighbour rebuild"),
    CK_NOT(Contacts, tmp_cap, "scratch of a neighbour rebuild"),
    CK_NOT(Contacts, old_first, "copied from the list at every neighbour rebuild"),
    CK_NOT(Contacts, old_j, "copied from the list at every neighbour rebuild"),
    CK_NOT(Contacts, old_ft, "copied from the list at every neighbour rebuild"),
    CK_NOT(Contacts, old_cap, "copied from the list at every neighbour rebuild"),
    CK_NOT(Contacts, old_fdp, "copied from the list at every neighbour rebuild"),
};
static const CkTable CONTACTS_T = CK_TABLE(Contacts, CONTACTS_F);

static const CkField SAW_F[] = {
    CK_SAME(Saw, mode), CK_VAL(Saw, x_tip, ck_saw_tip), CK_VAL(Saw, x_stop, ck_saw_stop), CK_VAL(Saw, withdrawn, ck_flag),
    CK_SAME(Saw, speed), CK_SAME(Saw, y_lo), CK_SAME(Saw, y_hi), CK_SAME(Saw, length),
    CK_ARR(Saw, ft, n_blade, ck_finite), CK_VAL(Saw, fx_total, ck_finite), CK_VAL(Saw, fx_grains, ck_finite),
    CK_VAL(Saw, work, ck_finite), CK_VAL(Saw, diss, ck_finite), CK_VAL(Saw, elastic, ck_finite),
    CK_ARR(Saw, fdp, n_blade, ck_finite),
    CK_NOT(Saw, bfx, "the blade's force of one step, used in that step"), CK_NOT(Saw, bfy, "likewise"),
    CK_NOT(Saw, btq, "likewise"), CK_NOT(Saw, bhit, "likewise (cleared by the gather)"),
    CK_SAME(Saw, n_cut), CK_VAL(Saw, next_cut, ck_next_cut), CK_SAME_ARR(Saw, cut_bond, n_cuts),
    CK_SAME_ARR(Saw, cut_x, n_cuts),
};
static const CkTable SAW_T = CK_TABLE(Saw, SAW_F);

static const CkField SIM_F[] = {
    CK_SAME(Sim, p), CK_SUB(Sim, g, GRAINS_T), CK_SUB(Sim, b, BONDS_T), CK_SUB(Sim, c, CONTACTS_T),
    CK_NOT(Sim, cells, "binned at every neighbour rebuild"), CK_SAME(Sim, law), CK_SUB(Sim, saw, SAW_T),
    CK_SAME(Sim, depth), CK_VAL(Sim, gx, ck_gravity_x), CK_VAL(Sim, gy, ck_gravity_y), CK_SAME(Sim, gx_full),
    CK_SAME(Sim, gy_full), CK_SAME(Sim, dt), CK_SAME(Sim, dt_crit), CK_VAL(Sim, t, ck_time),
    CK_VAL(Sim, step, ck_step), CK_SAME(Sim, skin), CK_VAL(Sim, local_damping, ck_damping),
    CK_VAL(Sim, need_rebuild, ck_flag), CK_VAL(Sim, n_rebuilds, ck_rebuilds),
    CK_NOT(Sim, threads, "run_prepare: the team size of this process"),
    CK_SAME(Sim, slab_y0), CK_SAME(Sim, slab_y1), CK_SAME(Sim, wl_y0), CK_SAME(Sim, wl_y1), CK_SAME(Sim, x_min),
    CK_SAME(Sim, x_max), CK_SAME(Sim, slab_thickness), CK_SAME(Sim, column_length), CK_SAME(Sim, porosity_slab),
    CK_SAME(Sim, porosity_wl), CK_SAME(Sim, wl_pitch), CK_SAME(Sim, wl_x0), CK_SAME(Sim, wl_n_forms),
    CK_SAME(Sim, wl_aligned),
    CK_NOT(Sim, lattice, "the scene builder"),
    CK_NOT(Sim, rig, "the virtual laboratory (a PST has no rigs)"), CK_NOT(Sim, n_rigs, "the virtual laboratory"),
    CK_VAL(Sim, energy, ck_energy), CK_NOT(Sim, plan, "step_assemble (function pointers of this process)"),
    CK_NOT(Sim, team, "measured by this process as it runs"),
    CK_VAL(Sim, timer, ck_timers),
};
static const CkTable SIM_T = CK_TABLE(Sim, SIM_F);

static const CkField POINTS_F[] = {
    CK_VAL(Points, n, ck_n_points), CK_CALL(reserve_points), CK_ARR(Points, t, n_points, ck_finite),
    CK_ARR(Points, x, n_points, ck_finite), CK_NOT(Points, cap, "reserve_points: this process's allocation"),
};
static const CkTable POINTS_T = CK_TABLE(Points, POINTS_F);

static const CkField SERIES_F[] = {
    CK_FILE(Series, out, CK_ANALYSIS_STREAM, with_analyses), CK_VAL(Series, n, ck_n_samples),
    CK_VAL(Series, front_last, ck_finite), CK_SUB(Series, advances, POINTS_T), CK_SUB(Series, fit, POINTS_T),
    CK_VAL(Series, sxx_best, ck_measure), CK_VAL(Series, sxx_best_x, ck_measure), CK_VAL(Series, sxx_best_t, ck_measure),
    CK_VAL(Series, t_front_end, ck_measure),
};
static const CkTable SERIES_T = CK_TABLE(Series, SERIES_F);

static const CkField INSITU_F[] = {
    CK_SAME(Insitu, any), CK_SAME(Insitu, crack), CK_SAME(Insitu, stress), CK_SAME(Insitu, arrest),
    CK_SAME(Insitu, beam), CK_SAME(Insitu, interval), CK_SAME(Insitu, onset_gap_m), CK_SAME(Insitu, n_forms),
    CK_SAME(Insitu, pitch), CK_NOT(Insitu, bond_form, "insitu_init, from the rest positions"),
    CK_ARR(Insitu, form_failed, n_forms, ck_flags8), CK_VAL(Insitu, n_contig, ck_n_contig),
    CK_VAL(Insitu, log_seen, ck_log_seen), CK_VAL(Insitu, onset_found, ck_flag),
    CK_VAL(Insitu, t_attached, ck_measure), CK_VAL(Insitu, saw_attached, ck_measure),
    CK_VAL(Insitu, t_onset, ck_measure), CK_VAL(Insitu, a_c, ck_measure),
    CK_ARR(Insitu, sxx, n_stress, ck_finite), CK_ARR(Insitu, syy, n_stress, ck_finite),
    CK_ARR(Insitu, sxy, n_stress, ck_finite), CK_VAL(Insitu, rise_max, ck_rise_max),
    CK_VAL(Insitu, rise_x, ck_measure), CK_VAL(Insitu, rise_t, ck_measure), CK_VAL(Insitu, surface_y, ck_measure),
    CK_SUB(Insitu, ser, SERIES_T),
};
static const CkTable INSITU_T = CK_TABLE(Insitu, INSITU_F);

static long n_hold_grains(const void *o, const Sim *s) { return ((const FrameHold *)o)->x ? s->g.n : 0; }
static long n_hold_stress(const void *o, const Sim *s) { return ((const FrameHold *)o)->sxx ? s->g.n : 0; }
static long n_hold_bonds(const void *o, const Sim *s) { return ((const FrameHold *)o)->intact ? s->b.n : 0; }

static const CkField HOLD_F[] = {
    CK_VAL(FrameHold, valid, ck_flag), CK_NOT(FrameHold, pad_, "padding"), CK_VAL(FrameHold, t, ck_hold_time),
    CK_VAL(FrameHold, saw_x, ck_measure), CK_VAL(FrameHold, front_x, ck_measure), CK_VAL(FrameHold, step, ck_hold_step),
    CK_ARR(FrameHold, x, n_hold_grains, ck_hold_coords), CK_ARR(FrameHold, y, n_hold_grains, ck_hold_coords),
    CK_ARR(FrameHold, vx, n_hold_grains, ck_hold_speeds), CK_ARR(FrameHold, vy, n_hold_grains, ck_hold_speeds),
    CK_ARR(FrameHold, om, n_hold_grains, ck_hold_finite), CK_ARR(FrameHold, sxx, n_hold_stress, ck_hold_finite),
    CK_ARR(FrameHold, syy, n_hold_stress, ck_hold_finite), CK_ARR(FrameHold, sxy, n_hold_stress, ck_hold_finite),
    CK_ARR(FrameHold, intact, n_hold_bonds, ck_hold_flags), CK_ARR(FrameHold, mode, n_hold_bonds, ck_hold_modes),
    CK_ARR(FrameHold, fn, n_hold_bonds, ck_hold_finite), CK_ARR(FrameHold, fs, n_hold_bonds, ck_hold_finite),
    CK_ARR(FrameHold, mom, n_hold_bonds, ck_hold_finite),
};
static const CkTable HOLD_T = CK_TABLE(FrameHold, HOLD_F);

static const CkField FRAMES_F[] = {
    CK_SAME(Frames, on), CK_SAME(Frames, snap_auto), CK_SAME(Frames, vtk_auto), CK_SAME(Frames, stress),
    CK_VAL(Frames, next_snap, ck_next_snap), CK_VAL(Frames, next_vtk, ck_next_vtk), CK_VAL(Frames, next_tick, ck_next_tick),
    CK_VAL(Frames, taken, ck_taken), CK_VAL(Frames, slab_broken_seen, ck_slab_broken_seen), CK_SAME(Frames, hold_period),
    CK_VAL(Frames, next_hold, ck_next_hold), CK_SUB(Frames, hold_a, HOLD_T), CK_SUB(Frames, hold_b, HOLD_T),
    CK_VAL(Frames, n, ck_n_frames), CK_VAL(Frames, rec, ck_frame_records),
    CK_NOT(Frames, sxx, "scratch of one frame"), CK_NOT(Frames, syy, "likewise"), CK_NOT(Frames, sxy, "likewise"),
};
static const CkTable FRAMES_T = CK_TABLE(Frames, FRAMES_F);

static const CkField STREAMS_F[] = {
    CK_FILE(RunStreams, ts, STREAM_TIMESERIES, always), CK_FILE(RunStreams, mk, STREAM_MARKERS, always),
    CK_NOT(RunStreams, markers, "markers_init, from the rest positions"), CK_SUB(RunStreams, ana, INSITU_T),
    CK_SUB(RunStreams, frames, FRAMES_T), CK_VAL(RunStreams, next_out, ck_next_out), CK_VAL(RunStreams, step0, ck_step0),
    CK_VAL(RunStreams, settle_wall, ck_nonneg), CK_VAL(RunStreams, wall_before, ck_nonneg),
    CK_VAL(RunStreams, checkpoint_every, ck_every), CK_VAL(RunStreams, next_checkpoint, ck_next_checkpoint),
    CK_VAL(RunStreams, scene, ck_scene),
};
static const CkTable STREAMS_T = CK_TABLE(RunStreams, STREAMS_F);

/* ---- the payload ------------------------------------------------------------------- */

typedef struct {
    unsigned char *d;
    size_t n, cap;
} Buf;

static void buf_put(Buf *b, const void *p, size_t n)
{
    if (b->n + n > b->cap) {
        b->cap = 2 * (b->n + n) + 4096;
        b->d = dem_realloc(b->d, b->cap);
    }
    if (n) memcpy(b->d + b->n, p, n);
    b->n += n;
}

static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *c = p;
    for (size_t k = 0; k < n; k++) {
        h ^= c[k];
        h *= 0x100000001b3ULL;
    }
    return h;
}

/* One record: name (prefix.member), size, bytes. */
static void put_record(Buf *b, const char *name, const void *p, uint64_t size)
{
    const uint32_t len = (uint32_t)strlen(name);
    buf_put(b, &len, sizeof len);
    buf_put(b, name, len);
    buf_put(b, &size, sizeof size);
    buf_put(b, p, (size_t)size);
}

/* A streamed file: flushed, and hashed from where the last checkpoint stopped. */
static CheckpointStream stream_mark(AtomicFile *a)
{
    CheckpointStream m = { -1, 0, "" };
    if (!a->f) return m;
    fflush(a->f);
    m.offset = ftell(a->f);
    const char *slash = strrchr(a->path, '/');
    snprintf(m.name, sizeof m.name, "%.255s", slash ? slash + 1 : a->path);
    FILE *in = fopen(a->tmp, "rb");
    unsigned char chunk[65536];
    if (in && fseek(in, a->hashed, SEEK_SET) == 0) {
        for (long left = m.offset - a->hashed; left > 0;) {
            const size_t got = fread(chunk, 1, left < (long)sizeof chunk ? (size_t)left : sizeof chunk, in);
            if (got == 0) break;
            a->hash = fnv(a->hash, chunk, got);
            a->hashed += (long)got;
            left -= (long)got;
        }
    }
    if (in) fclose(in);
    m.hash = a->hash;
    return m;
}

/* Bytes of one element of an array of structs, packed (its table: values only). */
static size_t packed_size(const CkTable *t)
{
    size_t n = 0;
    for (int k = 0; k < t->n; k++) n += t->f[k].size;
    return n;
}

/* count elements of t at p packed into out, or (unpack) out into p. */
static void pack(const CkTable *t, unsigned char *p, long count, unsigned char *out, int unpack)
{
    for (long e = 0; e < count; e++, p += t->size)
        for (int k = 0; k < t->n; k++) {
            if (unpack) memcpy(p + t->f[k].off, out, t->f[k].size);
            else memcpy(out, p + t->f[k].off, t->f[k].size);
            out += t->f[k].size;
        }
}

static void save_table(Buf *b, const CkTable *t, const char *prefix, const void *owner, const Sim *s)
{
    char name[256];
    for (int k = 0; k < t->n; k++) {
        const CkField *f = &t->f[k];
        const unsigned char *m = (const unsigned char *)owner + f->off;
        snprintf(name, sizeof name, "%s.%s", prefix, f->name);
        switch (f->kind) {
        case CK_VALUE:
        case CK_SAME_VALUE: put_record(b, name, m, f->size); break;
        case CK_ARRAY:
        case CK_SAME_ARRAY: {
            void *p = *(void *const *)m;
            long n = p ? f->count(owner, s) : 0;
            n = n > 0 ? n : 0;
            if (!f->sub) {
                put_record(b, name, p, (uint64_t)n * f->elem);
                break;
            }
            const size_t one = packed_size(f->sub);
            unsigned char *packed = dem_malloc((size_t)n * one + 1);
            pack(f->sub, p, n, packed, 0);
            put_record(b, name, packed, (uint64_t)n * one);
            free(packed);
        } break;
        case CK_STRUCT: save_table(b, f->sub, name, m, s); break;
        case CK_STREAM: {
            const CheckpointStream sm = stream_mark((AtomicFile *)m);
            put_record(b, name, &sm, sizeof sm);
        } break;
        default: break; /* rebuilt, or a restore-time call */
        }
    }
}

unsigned char *checkpoint_payload(const Sim *s, RunStreams *st, size_t *len)
{
    Buf b = { NULL, 0, 0 };
    save_table(&b, &SIM_T, "sim", s, s);
    save_table(&b, &STREAMS_T, "run", st, s);
    *len = b.n;
    return b.d;
}

/* ---- the file --------------------------------------------------------------------------- */

typedef CheckpointHeader Header;

static int next_any(Checkpoint *ck, char *name, size_t n, const unsigned char **p, uint64_t *size);

/* FNV-1a 64 of the running program's file (cached): another build, another hash. */
static uint64_t binary_hash(void)
{
    static uint64_t h;
    static int done;
    if (done) return h;
    h = FNV_OFFSET;
    FILE *f = fopen("/proc/self/exe", "rb");
    unsigned char chunk[65536];
    size_t got;
    while (f && (got = fread(chunk, 1, sizeof chunk, f)) > 0) h = fnv(h, chunk, got);
    if (f) fclose(f);
    done = 1;
    return h;
}

/* ---- images in memory (tests, the fuzz harness) ------------------------------------------ */

long checkpoint_image_field(const unsigned char *img, size_t len, const char *name, uint64_t *size)
{
    Checkpoint ck;
    memset(&ck, 0, sizeof ck);
    ck.data = (unsigned char *)img;
    ck.len = len;
    ck.pos = sizeof(Header) + sizeof(Params);
    char got[256];
    const unsigned char *p;
    while (next_any(&ck, got, sizeof got, &p, size))
        if (!strcmp(got, name)) return (long)(p - img);
    return -1;
}

void checkpoint_image_seal(unsigned char *img, size_t len, int what)
{
    Header h;
    if (len < sizeof h) return;
    memcpy(&h, img, sizeof h);
    if (what & CK_SEAL_LENGTH) h.payload_len = len - sizeof h - h.params_len;
    if (what & CK_SEAL_BINARY) h.binary = binary_hash();
    if (what & CK_SEAL_CHECKSUM) h.checksum = fnv(FNV_OFFSET, img + sizeof h, len - sizeof h);
    memcpy(img, &h, sizeof h);
}

int checkpoint_write(const char *dir, const Sim *s, RunStreams *st)
{
    size_t len;
    unsigned char *payload = checkpoint_payload(s, st, &len);
    Header h;
    memset(&h, 0, sizeof h);
    memcpy(h.magic, CK_MAGIC, sizeof h.magic);
    h.version = CK_VERSION;
    h.binary = binary_hash();
    h.params_len = sizeof s->p;
    h.payload_len = len;
    h.checksum = fnv(fnv(FNV_OFFSET, &s->p, sizeof s->p), payload, len);
    AtomicFile af;
    FILE *f = atomic_open(&af, dir, CHECKPOINT_FILE);
    int bad = fwrite(&h, sizeof h, 1, f) != 1 || fwrite(&s->p, sizeof s->p, 1, f) != 1 ||
              (len && fwrite(payload, len, 1, f) != 1);
    free(payload);
    if (bad) {
        atomic_abort(&af);
        fprintf(stderr, "pst: error: cannot write %s/%s\n", dir, CHECKPOINT_FILE);
        return -1;
    }
    return atomic_commit(&af);
}

/* Why the header h of a file of `size` bytes is refused, or NULL; the
 * lengths are compared with the file's own before anything is allocated. */
static const char *header_refused(const Header *h, int got, uint64_t size, int check_binary, char *buf, size_t len)
{
    if (!got || memcmp(h->magic, CK_MAGIC, sizeof h->magic)) {
        snprintf(buf, len, "not a snowdem checkpoint (%llu bytes%s)", (unsigned long long)size,
                 got ? ", another magic" : ", shorter than a checkpoint's header");
        return buf;
    }
    if (h->version != CK_VERSION) {
        snprintf(buf, len, "a checkpoint of another format version (%u; this pst reads %u)", h->version, CK_VERSION);
        return buf;
    }
    if (check_binary && h->binary != binary_hash())
        return "written by another build of pst (struct layouts may differ): resume it with that binary, or rerun";
    if (h->params_len != sizeof(Params)) {
        snprintf(buf, len, "parameters of another size (%llu bytes; this pst's are %zu)", (unsigned long long)h->params_len,
                 sizeof(Params));
        return buf;
    }
    const uint64_t body = size - sizeof *h - sizeof(Params); /* size >= both: the header was read */
    if (size < sizeof *h + sizeof(Params) || h->payload_len > body) {
        snprintf(buf, len, "truncated: the file has %llu bytes, its header's payload length says %llu more than the "
                 "parameters", (unsigned long long)size, (unsigned long long)h->payload_len);
        return buf;
    }
    if (h->payload_len < body) {
        snprintf(buf, len, "trailing bytes: the file has %llu more bytes than its header says", (unsigned long long)(body - h->payload_len));
        return buf;
    }
    return NULL;
}

/* check_binary = 0: a checkpoint of any build (two of one build are compared). */
static int load_file(const char *dir, Checkpoint *ck, int check_binary, uint64_t *binary, char *err, size_t errlen)
{
    memset(ck, 0, sizeof *ck);
    snprintf(ck->path, sizeof ck->path, "%s/%s", dir, CHECKPOINT_FILE);
    FILE *f = fopen(ck->path, "rb");
    struct stat sb;
    if (!f || fstat(fileno(f), &sb) != 0 || !S_ISREG(sb.st_mode)) {
        snprintf(err, errlen, "%s: no checkpoint to resume (%s; pst run --checkpoint-every T writes one)", ck->path,
                 f ? "not a regular file" : strerror(errno));
        if (f) fclose(f);
        return 1;
    }
    Header h;
    memset(&h, 0, sizeof h);
    const int got = fread(&h, sizeof h, 1, f) == 1;
    char why_buf[256];
    const char *why = header_refused(&h, got, (uint64_t)sb.st_size, check_binary, why_buf, sizeof why_buf);
    if (!why) {
        ck->len = (size_t)(h.params_len + h.payload_len);
        ck->data = dem_malloc(ck->len + 1);
        if (fread(ck->data, 1, ck->len, f) != ck->len || fgetc(f) != EOF) why = "truncated or grown while it was read";
        else if (fnv(FNV_OFFSET, ck->data, ck->len) != h.checksum) why = "corrupted (checksum mismatch)";
    }
    fclose(f);
    *binary = h.binary;
    if (!why) return 0;
    snprintf(err, errlen, "%s: refused: %s", ck->path, why);
    checkpoint_free(ck);
    return 1;
}

int checkpoint_load(const char *dir, Checkpoint *ck, char *err, size_t errlen)
{
    uint64_t binary;
    return load_file(dir, ck, 1, &binary, err, errlen);
}

void checkpoint_free(Checkpoint *ck)
{
    free(ck->data);
    ck->data = NULL;
    ck->len = ck->pos = 0;
    ck->n_stream = 0;
}

int checkpoint_params(Checkpoint *ck, Params *p, char *err, size_t errlen)
{
    char why[1536];
    if (ck->len < sizeof *p) {
        snprintf(err, errlen, "%s: refused: no parameters", ck->path);
        return 1;
    }
    memcpy(p, ck->data, sizeof *p);
    ck->pos = sizeof *p;
    if (params_validate(p, why, sizeof why)) {
        snprintf(err, errlen, "%s: refused: its parameters are not a scene's: %s", ck->path, why);
        return 1;
    }
    return 0;
}

/* ---- restoring ---------------------------------------------------------------------------- */

/* The printable start of a record name, for a message. */
static void shown_name(const unsigned char *p, uint32_t len, char *out, size_t n)
{
    size_t k = 0;
    for (; k < len && k + 1 < n && k < 64; k++) out[k] = p[k] >= 0x20 && p[k] < 0x7f ? (char)p[k] : '?';
    out[k] = '\0';
}

/* The next record, which must be `name`: its bytes and size. */
static const unsigned char *get_record(Checkpoint *ck, const char *name, uint64_t *size, char *err, size_t errlen)
{
    uint32_t len;
    if (ck->len - ck->pos < sizeof len) goto short_;
    memcpy(&len, ck->data + ck->pos, sizeof len);
    ck->pos += sizeof len;
    if (ck->len - ck->pos < (uint64_t)len + sizeof *size) goto short_;
    if (len != strlen(name) || memcmp(ck->data + ck->pos, name, len)) {
        char found[80];
        shown_name(ck->data + ck->pos, len, found, sizeof found);
        snprintf(err, errlen, "%s: refused: expected the record %s, found '%s'", ck->path, name, found);
        return NULL;
    }
    ck->pos += len;
    memcpy(size, ck->data + ck->pos, sizeof *size);
    ck->pos += sizeof *size;
    if (*size > ck->len - ck->pos) goto short_;
    const unsigned char *p = ck->data + ck->pos;
    ck->pos += (size_t)*size;
    return p;
short_:
    snprintf(err, errlen, "%s: refused: it ends inside the record %s", ck->path, name);
    return NULL;
}

/* Where a stream's saved prefix is: the temporary of a killed run, else the
 * committed file of an interrupted one. */
static void stream_source(const CheckpointStream *m, const char *dir, char *tmp, char *fin, size_t n, int *from_tmp)
{
    snprintf(tmp, n, "%s/.%s.tmp", dir, m->name);
    snprintf(fin, n, "%s/%s", dir, m->name);
    *from_tmp = access(tmp, F_OK) == 0;
}

/* The saved prefix of a stream is on disk, as long and with the hash saved
 * (nothing written). */
static int stream_verify(const CheckpointStream *m, const char *dir, char *err, size_t errlen)
{
    char tmp[4400], fin[4400];
    int from_tmp;
    stream_source(m, dir, tmp, fin, sizeof tmp, &from_tmp);
    FILE *in = fopen(from_tmp ? tmp : fin, "rb");
    if (!in) {
        snprintf(err, errlen, "%s: cannot resume it (%s): the checkpoint needs its first %lld bytes", fin,
                 strerror(errno), (long long)m->offset);
        return 1;
    }
    uint64_t h = FNV_OFFSET;
    unsigned char chunk[65536];
    int64_t left = m->offset;
    while (left > 0) {
        const size_t got = fread(chunk, 1, left < (int64_t)sizeof chunk ? (size_t)left : sizeof chunk, in);
        if (got == 0) break;
        h = fnv(h, chunk, got);
        left -= (int64_t)got;
    }
    fclose(in);
    if (left > 0 || h != m->hash) {
        snprintf(err, errlen, "%s: %s since the checkpoint: cannot resume", fin, left > 0 ? "shorter" : "changed");
        return 1;
    }
    return 0;
}

/* DIR/NAME reopened after its verified first m->offset bytes; nonzero only
 * when the disk fails. */
static int stream_reopen(AtomicFile *a, const CheckpointStream *m, const char *dir)
{
    char tmp[4400], fin[4400], aside[4400];
    int from_tmp;
    stream_source(m, dir, tmp, fin, sizeof tmp, &from_tmp);
    snprintf(aside, sizeof aside, "%s/.%s.resume", dir, m->name);
    if (from_tmp && rename(tmp, aside) != 0) return 1;
    FILE *in = fopen(from_tmp ? aside : fin, "rb");
    if (!in) return 1;
    FILE *out = atomic_open(a, dir, m->name);
    unsigned char chunk[65536];
    int64_t left = m->offset;
    while (left > 0) {
        const size_t got = fread(chunk, 1, left < (int64_t)sizeof chunk ? (size_t)left : sizeof chunk, in);
        if (got == 0 || fwrite(chunk, 1, got, out) != got) break;
        left -= (int64_t)got;
    }
    fclose(in);
    if (left > 0) {
        atomic_abort(a);
        if (from_tmp) rename(aside, tmp);
        return 1;
    }
    if (from_tmp) unlink(aside);
    a->hash = m->hash;
    a->hashed = (long)m->offset;
    return 0;
}

/* The state the checks see. */
typedef struct {
    Checkpoint *ck;
    Sim *s;
    const RunStreams *st;
    char *err;
    size_t errlen;
} Restore;

/* Runs f's check on the restored data; nonzero with "PATH: refused: NAME why". */
static int checked(const Restore *r, const CkField *f, const char *name, const void *owner, const void *data, long n)
{
    if (!f->check) return 0;
    char why[512] = "";
    const CkCtx c = { r->s, r->st, owner, r->ck->len - r->ck->pos, why, sizeof why };
    if (!f->check(&c, data, n)) return 0;
    snprintf(r->err, r->errlen, "%s: refused: %s%s", r->ck->path, name, why);
    return 1;
}

/* A stream's mark, checked and kept for reopening once everything is checked. */
static int pending_stream(const Restore *r, const CkField *f, const char *name, void *owner, const unsigned char *p)
{
    Checkpoint *ck = r->ck;
    CheckpointStream m;
    memcpy(&m, p, sizeof m);
    char why[512] = "";
    const CkCtx c = { r->s, r->st, owner, ck->len - ck->pos, why, sizeof why };
    if (ck_stream_mark(&c, &m, f->why, (int)f->count(owner, r->s))) {
        snprintf(r->err, r->errlen, "%s: refused: %s%s", ck->path, name, why);
        return 1;
    }
    if (m.offset < 0) return 0; /* not open in this run */
    if (ck->n_stream == CK_MAX_STREAMS) {
        snprintf(r->err, r->errlen, "%s: refused: %s: more streams than a run has", ck->path, name);
        return 1;
    }
    ck->stream[ck->n_stream] = m;
    ck->stream_file[ck->n_stream++] = (AtomicFile *)((unsigned char *)owner + f->off);
    return 0;
}

/* The bytes p (size bytes) of field f of owner, checked and restored. */
static int restore_field(const Restore *r, const CkField *f, const char *name, void *owner, const unsigned char *p,
                         uint64_t size)
{
    unsigned char *m = (unsigned char *)owner + f->off;
    uint64_t want = f->kind == CK_STREAM ? sizeof(CheckpointStream) : f->size;
    void *dst = m;
    long n_elem = 1;
    if (f->kind == CK_ARRAY || f->kind == CK_SAME_ARRAY) {
        dst = *(void **)m;
        n_elem = dst ? f->count(owner, r->s) : 0;
        n_elem = n_elem > 0 ? n_elem : 0;
        want = (uint64_t)n_elem * (f->sub ? packed_size(f->sub) : f->elem);
    }
    if (size != want) {
        snprintf(r->err, r->errlen, "%s: refused: %s has %llu bytes, this scene %llu", r->ck->path, name,
                 (unsigned long long)size, (unsigned long long)want);
        return 1;
    }
    if ((f->kind == CK_SAME_VALUE || f->kind == CK_SAME_ARRAY) && size && memcmp(dst, p, (size_t)size)) {
        snprintf(r->err, r->errlen, "%s: refused: %s differs from the scene built from its parameters", r->ck->path, name);
        return 1;
    }
    if (f->kind == CK_STREAM) return pending_stream(r, f, name, owner, p);
    if (f->kind == CK_ARRAY && f->sub) pack(f->sub, dst, n_elem, (unsigned char *)p, 1);
    else if (size) memcpy(dst, p, (size_t)size);
    return checked(r, f, name, owner, dst, n_elem);
}

static int restore_table(const Restore *r, const CkTable *t, const char *prefix, void *owner)
{
    char name[256];
    for (int k = 0; k < t->n; k++) {
        const CkField *f = &t->f[k];
        snprintf(name, sizeof name, "%s.%s", prefix, f->name);
        if (f->kind == CK_HOOK) {
            f->hook(owner, r->s);
            continue;
        }
        if (f->kind == CK_REBUILT) continue;
        if (f->kind == CK_STRUCT) {
            if (restore_table(r, f->sub, name, (unsigned char *)owner + f->off)) return 1;
            continue;
        }
        uint64_t size;
        const unsigned char *p = get_record(r->ck, name, &size, r->err, r->errlen);
        if (!p || restore_field(r, f, name, owner, p, size)) return 1;
    }
    return 0;
}

/* Every stream verified, then reopened (a refusal writes nothing). */
static int reopen_streams(Checkpoint *ck, const char *dir, char *err, size_t errlen)
{
    for (int k = 0; k < ck->n_stream; k++)
        if (stream_verify(&ck->stream[k], dir, err, errlen)) return 1;
    for (int k = 0; k < ck->n_stream; k++)
        if (stream_reopen(ck->stream_file[k], &ck->stream[k], dir)) {
            snprintf(err, errlen, "%s/%s: cannot reopen it to resume (%s)", dir, ck->stream[k].name, strerror(errno));
            return -1;
        }
    return 0;
}

int checkpoint_restore(Checkpoint *ck, Sim *s, RunStreams *st, const char *dir, char *err, size_t errlen)
{
    Restore r = { ck, s, NULL, err, errlen };
    ck->n_stream = 0;
    if (restore_table(&r, &SIM_T, "sim", s)) return 1;
    /* the run phase's stages (the settling is over), without priming: the
     * saved forces are those of the last step, as velocity Verlet needs */
    step_assemble(s, 0);
    run_streams_init(s, st);
    r.st = st;
    if (restore_table(&r, &STREAMS_T, "run", st)) return 1;
    if (ck->pos != ck->len) {
        snprintf(err, errlen, "%s: refused: %zu bytes left after the last field", ck->path, ck->len - ck->pos);
        return 1;
    }
    return reopen_streams(ck, dir, err, errlen);
}

/* ---- comparing two checkpoints ------------------------------------------------------------------ */

/* The next record of ck: its name (NUL-terminated copy), bytes and size; 0 at the end. */
static int next_any(Checkpoint *ck, char *name, size_t n, const unsigned char **p, uint64_t *size)
{
    uint32_t len;
    if (ck->pos > ck->len || ck->len - ck->pos < sizeof len) return 0;
    memcpy(&len, ck->data + ck->pos, sizeof len);
    if (len >= n || ck->len - ck->pos - sizeof len < (uint64_t)len + sizeof *size) return 0;
    memcpy(name, ck->data + ck->pos + sizeof len, len);
    name[len] = '\0';
    ck->pos += sizeof len + len;
    memcpy(size, ck->data + ck->pos, sizeof *size);
    ck->pos += sizeof *size;
    if (*size > ck->len - ck->pos) return 0;
    *p = ck->data + ck->pos;
    ck->pos += (size_t)*size;
    return 1;
}

int checkpoint_compare(const char *dir_a, const char *dir_b, const char *const *skip, char *diff, size_t len)
{
    Checkpoint a, b;
    uint64_t bin_a, bin_b;
    if (load_file(dir_a, &a, 0, &bin_a, diff, len)) return -1;
    if (load_file(dir_b, &b, 0, &bin_b, diff, len)) {
        checkpoint_free(&a);
        return -1;
    }
    int status = bin_a != bin_b || memcmp(a.data, b.data, sizeof(Params)) != 0;
    if (status) snprintf(diff, len, bin_a != bin_b ? "written by different builds" : "the parameters differ");
    a.pos = b.pos = sizeof(Params);
    char na[256], nb[256];
    const unsigned char *pa = NULL, *pb = NULL;
    uint64_t sa = 0, sb = 0;
    while (!status) {
        const int ga = next_any(&a, na, sizeof na, &pa, &sa), gb = next_any(&b, nb, sizeof nb, &pb, &sb);
        if (!ga || !gb) {
            if (ga != gb) snprintf(diff, len, "one checkpoint has more fields (%s)", ga ? na : nb);
            status = ga != gb;
            break;
        }
        int skipped = 0;
        for (int k = 0; skip && skip[k]; k++) skipped |= !strcmp(na, skip[k]);
        if (strcmp(na, nb) || sa != sb || (!skipped && sa && memcmp(pa, pb, (size_t)sa))) {
            snprintf(diff, len, "%s differs (%llu and %llu bytes)", na, (unsigned long long)sa, (unsigned long long)sb);
            status = 1;
        }
    }
    checkpoint_free(&a);
    checkpoint_free(&b);
    return status;
}

/* ---- the layouts, for the test ---------------------------------------------------------------- */

int checkpoint_layouts(CheckpointLayout *out, int max)
{
    const CkTable *all[] = { &SIM_T, &GRAINS_T, &BONDS_T, &BREAK_T, &CONTACTS_T, &SAW_T, &STREAMS_T, &INSITU_T, &SERIES_T, &POINTS_T, &FRAMES_T, &HOLD_T };
    int n = 0;
    for (size_t k = 0; k < sizeof all / sizeof all[0] && n < max; k++) {
        CheckpointLayout *l = &out[n++];
        l->name = all[k]->name;
        l->size = all[k]->size;
        l->n = 0;
        for (int q = 0; q < all[k]->n && l->n < 64; q++) {
            const CkField *f = &all[k]->f[q];
            if (f->kind == CK_HOOK) continue;
            l->member[l->n++] = (CheckpointMember){ f->name, f->off, f->size };
        }
    }
    return n;
}

