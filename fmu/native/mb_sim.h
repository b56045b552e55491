/* mb_sim.h -- the native time-domain model of the moored body (mirror of moored_body.time_domain.Simulator).
 *
 * Contract between the physics (mb_sim.c and friends) and the FMI glue (fmi2.c, fmi3.c). SI units throughout.
 * No globals: everything lives in MBSim. Every function that can fail returns MB_OK or MB_ERROR and fills an
 * MBError (message names the variable, its value, the allowed range and the unit, like ParameterError).
 *
 * Ownership: this header's physics API belongs to the physics engineer; changes are announced in
 * /work/coord/NATIVE-NOTES.md.
 */
#ifndef MB_SIM_H
#define MB_SIM_H

#include <stddef.h>
#include <stdint.h>

#define MB_OK 0
#define MB_ERROR 1
#define MB_NOMEM 2

typedef struct {
    char message[512];
} MBError;

enum { MB_WAVES_NONE = 0, MB_WAVES_REGULAR = 1, MB_WAVES_IRREGULAR = 2 };
enum { MB_DAMPING_LINEAR = 0, MB_DAMPING_QUADRATIC = 1 };
enum { MB_CABLE_TAUT = 0, MB_CABLE_ELASTIC = 1, MB_CABLE_EXTERNAL = 2 };

/* Parameters: the FMU's parameters (fmu/moored_body_slave.py tables), SI. */
typedef struct {
    /* case.* (Case.replace fields; Scheme A defaults from moored_body.body.scheme_a) */
    double depth;             /* m, INFINITY for deep water */
    double cable_length;      /* m */
    double submergence;       /* m, used only with depth INFINITY */
    double static_tension;    /* N */
    double snap_tension;      /* N, INFINITY if not a limit */
    double heading;           /* rad */
    double zg;                /* m */
    double attachment_offset; /* m */
    double drag_coefficient;  /* 1 */
    double surge_drag;        /* kg/m */
    double inertia_cg;        /* kg m^2; 0 = library default (body.py) */
    /* waves.* (WaveField) */
    int waves_kind;           /* MB_WAVES_* */
    double amplitude;         /* m */
    double omega;             /* rad/s */
    double hs;                /* m */
    int n_components;         /* 1..5000 */
    int64_t seed;             /* seed of the portable generator */
    double omega_min;         /* rad/s */
    double omega_max;         /* rad/s */
    /* settings.* (TimeDomainSettings) */
    int damping;              /* MB_DAMPING_* */
    double cda;               /* m */
    int cable;                /* MB_CABLE_* */
    double axial_stiffness;   /* N */
    int orbital_velocity;     /* bool */
    double ramp_time;         /* s */
    double max_step;          /* s */
} MBParams;

/* Inputs, held over a communication step. */
typedef struct {
    double current_speed;     /* m/s */
    double current_direction; /* rad */
    double external_force[5]; /* N, N, N, N m, N m: surge, sway, heave, pitch, yaw about O */
    /* settings.cable = external: force of the external cable on the body at the attachment point,
     * earth frame (N), and its axial stiffness (N/m, >= 0; 0 = explicit coupling) */
    double cable_force[3];
    double cable_stiffness;
} MBInputs;

/* Outputs of the current state (Simulator.outputs, plus the new ones). */
typedef struct {
    double surge, sway, heave, pitch, yaw;                      /* m, m, m, rad, rad */
    double surge_velocity, sway_velocity, heave_velocity;       /* m/s */
    double pitch_rate, yaw_rate;                                /* rad/s */
    double tension;             /* N, never negative (0 while slack) */
    double tension_linear;      /* N, the linear model's value (may be negative) */
    double tension_oscillatory; /* N, tension - T_s */
    double cable_angle;         /* rad */
    int slack;                  /* bool */
    int slack_count, snap_count, overload_count;
    double wave_elevation;      /* m */
    int tension_limit, angle_limit; /* bool */
    double attachment_position[3];  /* m, earth frame, origin at the anchor */
    double attachment_velocity[3];  /* m/s, earth frame */
} MBOutputs;

typedef struct MBSim MBSim; /* opaque; defined in mb_sim.c */

void mb_params_default(MBParams *p);                 /* Scheme A nominal case, WaveField(), TimeDomainSettings() */
int mb_params_check(const MBParams *p, MBError *err); /* every range check of Case/WaveField/TimeDomainSettings */
MBSim *mb_sim_new(const MBParams *p, MBError *err);  /* NULL with err filled (MB_ERROR) or NULL with "out of memory" */
void mb_sim_free(MBSim *s);
double mb_sim_time(const MBSim *s);                  /* s since start */
int mb_sim_step(MBSim *s, double dt, const MBInputs *u, MBError *err); /* state unchanged on error */
void mb_sim_outputs(const MBSim *s, const MBInputs *u, MBOutputs *y);
size_t mb_sim_state_size(const MBSim *s);            /* bytes */
int mb_sim_state_save(const MBSim *s, void *buf, size_t n);
int mb_sim_state_load(MBSim *s, const void *buf, size_t n, MBError *err); /* bit-exact restore */

#endif
