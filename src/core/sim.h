/* sim.h -- the simulation state: grains, bonds, contacts, saw, and the Sim that owns them.
 *
 * Units: SI throughout (m, kg, s, N, Pa, rad).  The model is two-dimensional:
 * grains are discs of out-of-plane depth `depth` (m), the same for every grain,
 * so masses, stresses and energies are those of a slice of that depth
 * (docs/MODEL.md derives depth = pi * r_slab from the paper's Eq. 4).
 *
 * Layout: grains are a struct of arrays; bonds and contacts
 * are flat pair tables holding their history and, each step, the force and
 * torques they exert (computed once per pair).  Grains then *gather* those pair
 * results through a per-grain incidence list in a fixed order, so the result
 * does not depend on the number of threads.
 */
#ifndef SNOWDEM_SIM_H
#define SNOWDEM_SIM_H

#include <stddef.h>
#include <stdint.h>

#include "core/params.h"
#include "core/snow.h" /* g, pi */
#include "engine/schedule.h" /* TeamPlan, the engine's state in Sim */


enum Layer { LAYER_SUBSTRATUM = 0, LAYER_WL = 1, LAYER_SLAB = 2, LAYER_RIG = 3, N_LAYERS = 4 };

/* Grains.  Mobile grains occupy [0, n_mobile); fixed ones (never integrated)
 * follow in [n_mobile, n). */
typedef struct {
    int n, n_mobile;
    double *x, *y;          /* centre position (m) */
    double *vx, *vy;        /* velocity (m/s) */
    double *th, *om;        /* rotation (rad), angular velocity (rad/s) */
    double *fx, *fy, *tq;   /* force (N) and torque (N m) of the current step */
    double *r;              /* radius (m) */
    double *m, *inv_m;      /* mass (kg); inv_m = 0 for fixed grains */
    double *moi, *inv_moi;  /* moment of inertia m r^2 / 2 (kg m^2) */
    double *x_ref, *y_ref;  /* rest position after settling (m), for displacements */
    double *x_build, *y_build; /* position at the last neighbour rebuild (m) */
    uint8_t *layer;         /* enum Layer */
} Grains;

/* Compressed incidence list: for grain g, entries [off[g], off[g+1]) of `ent`
 * hold 2*pair + side (side 0: the grain is pair.i, side 1: pair.j). */
typedef struct {
    int *off, *ent;
    int n_ent, cap_ent;
} Incidence;

/* Bond kinds: the material a bond belongs to (stiffness, strength, cross-section). */
/* BOND_INTERFACE: the weak layer's bonds to the slab (WL properties; a kind
 * of their own so that breakage at the interface is logged apart). */
enum BondKind { BOND_SLAB = 0, BOND_WL = 1, BOND_INTERFACE = 2, N_BOND_KINDS = 3 };
enum BreakMode { BREAK_NONE = 0, BREAK_TENSION = 1, BREAK_SHEAR = 2, BREAK_BENDING = 3, BREAK_SAW = 4 };

/* Per-kind constants of the parallel bond (docs/MODEL.md, "Parallel bond"). */
typedef struct {
    double kn, ks, km;      /* bond normal, shear (N/m) and bending (N m/rad) stiffness */
    double kcn, kcs;        /* contact springs acting with the bond while it is intact (N/m) */
    double rb, area, inertia; /* bond radius (m), cross-section A = 2 rb depth (m^2), I = 2 depth rb^3/3 (m^4) */
    double sig_t, sig_s;    /* tensile and shear strength of the bond (Pa); inf: unbreakable */
    double u_fail;          /* softening: the bond breaks at u_fail times its peak deformation (1: brittle) */
} BondKindParams;

/* One bond breakage, logged in the serial break phase (bond.h: flagged, then broken in order). */
typedef struct {
    double t, x, y;         /* time (s), bond midpoint at breakage (m) */
    int bond, i, j;
    uint8_t mode, kind;
} BreakEvent;

typedef struct {
    int n;
    int n_stable;           /* bonds [0, n_stable) cannot break; [n_stable, n) are checked */
    int *i, *j;             /* grain indices, i < j */
    uint8_t *kind;          /* enum BondKind */
    uint8_t *intact;        /* 1 while the bond holds */
    uint8_t *mode;          /* enum BreakMode once broken */
    uint8_t *handover;      /* broken bond whose contact history awaits the contact list */
    double *L0;             /* rest length (m) */
    double *fn, *fs, *mom;  /* bond history: normal (tension > 0, N), shear (N), moment (N m) */
    double *cfs;            /* contact tangential force carried while bonded (N) */
    double *umax;           /* largest utilisation max(sigma/sigma_t, tau/sigma_s) reached (softening history) */
    double *t_break;        /* time of breakage (s) */
    double *diss;           /* energy accounting: dashpot dissipation of each bond (J) */
    double *fdp;            /* energy accounting: dashpot force of the last step (N) */
    double *px, *py, *ti, *tj; /* this step: force on i (N), torque on i and on j (N m) */
    /* for the vector loops over bonds: lane = kind while intact, -1 once
     * broken (32-bit, so that a loop runs at the width of its doubles; kept
     * with intact by bonds_add, bonds_finalize, bond_break, bonds_prepare);
     * cdamp = 2 xi sqrt(m_eff k_n), the contact dashpot's coefficient, by
     * bonds_prepare at every step_assemble (a division and a square root
     * less per bond and step) */
    int *lane;
    double *cdamp;
    int cap_prep;           /* bonds the kernel constants have room for */
    Incidence inc;          /* per-grain incident bonds */
    BondKindParams kp[N_BOND_KINDS];
    int n_broken[N_BOND_KINDS]; /* broken bonds by kind */
    BreakEvent *log;
    int n_log, cap_log;
} Bonds;

/* Potential contacts: unbonded pairs closer than r_i + r_j + skin (a Verlet list). */
typedef struct {
    int n, cap;
    int *i, *j;             /* i < j */
    double *ft;             /* tangential spring force history (N), along t = perp(n) */
    double *px, *py, *ti, *tj;
    int *first;             /* first[g]: first pair with i == g (pairs are sorted by i, then j) */
    Incidence inc;
    /* rebuild scratch: per-grain candidate partners, tmp_cap slots each */
    int *tmp, *tmp_n, tmp_cap;
    int *old_first, *old_j;
    double *old_ft;
    int old_cap;
    double *diss;           /* energy accounting: dissipated by each pair since the last rebuild (J) */
    double *fdp, *old_fdp;  /* energy accounting: dashpot force of the last step (N), carried over rebuilds */
} Contacts;

/* Cell list over the domain, rebuilt with the contact list. */
typedef struct {
    double x0, y0, size;    /* origin and edge of a cell (m) */
    int nx, ny;
    int *start, *count, *idx; /* grains of cell c: idx[start[c] .. start[c]+count[c]) */
    int *cell_of;
} Cells;

/* Contact-law constants (Table 1). */
typedef struct {
    double kn, ks, mu;
    double damp_ratio;      /* xi from the restitution coefficient */
} ContactLaw;

/* The saw: a rigid blade of thickness h moving along x at speed v, or a cut. */
typedef struct {
    int mode;               /* SAW_BLADE or SAW_CUT */
    double x_tip;           /* current tip position (m) */
    double x_stop;          /* the tip stops here (m) */
    int withdrawn;          /* the saw was pulled out at the onset (saw.stop_at_onset) */
    double speed;           /* m/s */
    double y_lo, y_hi;      /* kerf band (m) */
    double length;          /* blade length behind the tip (m) */
    double *ft;             /* per-grain tangential history against the blade (N) */
    double fx_total;        /* force the grains exert on the blade (N), last step */
    double fx_grains;       /* force the blade exerts on the grains along x (N), last step */
    double work;            /* energy accounting: work of the blade on the grains (J) */
    double diss;            /* energy dissipated in the blade contacts (J) */
    double elastic;         /* energy in the blade contact springs now (J) */
    double *fdp;            /* per grain: dashpot force against the blade, last step (N) */
    /* per grain: the blade's force and torque this step, for the gather
     * (bhit = 1 where the blade touches; the gather clears it) */
    double *bfx, *bfy, *btq;
    uint8_t *bhit;
    /* idealised cut: WL bonds that cross the kerf, sorted by crossing x */
    int n_cut, next_cut;
    int *cut_bond;
    double *cut_x;
} Saw;

/* Timers of the step phases (s), accumulated over the run. */
enum Timer { T_NEIGH, T_CONTACT, T_BOND, T_SAW, T_GATHER, T_INTEGRATE, T_BREAK, T_OUTPUT, N_TIMERS };

/* The slab's square lattice, for analyses that need neighbours in x and y:
 * grain[iy*nx + ix] is the grain in column ix, row iy (row ny-1 on top);
 * hbond[iy*(nx-1) + ix] the bond between columns ix and ix+1 of row iy. */
typedef struct {
    int nx, ny;
    double x0, y0, pitch;   /* centre of grain (0,0) and lattice spacing 2r (m) */
    int *grain, *hbond;
} SlabLattice;

/* A rigid plate of the virtual laboratory: fixed grains moved at a prescribed
 * velocity by the rig stage; the force the sample exerts on it is measured. */
#define MAX_RIGS 2
typedef struct {
    int n;
    int *grain;
    double vx, vy;          /* prescribed velocity (m/s) */
} Rig;

/* Energy accounting (analysis.energy): where the work of gravity and of the saw
 * went.  Dissipation is summed per pair in the kernels (no reductions in the
 * loop), folded here in pair order at neighbour rebuilds. */
typedef struct {
    int on;
    double contacts_folded; /* dissipation of contact pairs before the last rebuild (J) */
    double broken;          /* elastic energy lost when bonds broke (J) */
    double e0;              /* kinetic + elastic + potential energy at t = 0 (J) */
} Energy;

typedef struct Sim Sim;
typedef void (*StageFn)(Sim *s);

/* The time step a scene needs (step_assemble, src/engine/step.h): the kernel
 * variants for the effects it names, and which optional parts it has. */
typedef struct {
    StageFn contacts;       /* contact kernel, NULL without contacts */
    StageFn bonds_stable, bonds_breakable; /* bond kernels of the two ranges, NULL if a range is empty */
    int neighbours;         /* potential-contact list kept (contacts named) */
    int blade, cut;         /* the saw as a blade (forces) or a cut (bond removal) */
    int rigs;               /* plates of the virtual laboratory */
    int gravity;            /* gravity acts (effects.gravity) */
    int damped;             /* local non-viscous damping (settling, or run.damping > 0) */
    int settling;           /* gravity ramps up from ramp_t0 over ramp_time */
    double ramp_t0, ramp_time;
} StepPlan;

struct Sim {
    Params p;
    Grains g;
    Bonds b;
    Contacts c;
    Cells cells;
    ContactLaw law;
    Saw saw;
    double depth;           /* out-of-plane depth of the 2D model (m) */
    double gx, gy;          /* gravity in force now (m/s^2) */
    double gx_full, gy_full; /* gravity of the scene (m/s^2); ramped up while settling */
    double dt, dt_crit;     /* time step and its stable bound (s) */
    double t;               /* time (s); negative during settling */
    long step;
    double skin;            /* neighbour skin (m) */
    double wl_pitch, wl_x0; /* weak-layer form spacing (m); form m spans [x0 + m pitch, x0 + (m+1) pitch) */
    int wl_n_forms;
    int wl_aligned;         /* every form's top grain right below a slab grain (bond normal to the interface) */
    double local_damping;   /* local non-viscous damping coefficient (settling; the PST's run.damping) */
    int need_rebuild;       /* a bond broke with contact history to hand over */
    long n_rebuilds;
    int threads;
    /* geometry of the built scene (m) */
    double slab_y0, slab_y1, wl_y0, wl_y1, x_min, x_max;
    double slab_thickness, column_length, porosity_slab, porosity_wl;
    SlabLattice lattice;
    Rig rig[MAX_RIGS];
    int n_rigs;
    Energy energy;
    StepPlan plan;          /* the assembled step */
    TeamPlan team;          /* team sizes tried and their cost per step (engine/schedule.h) */
    double timer[N_TIMERS];
};

#endif
