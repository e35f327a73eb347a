/* railsym's compiled nonlinear vehicle: the right-hand side x' = f(t, x) of
 * railsym.nonlinear.system and a Dormand-Prince 5(4) integration loop over it. Compiled
 * together with two generated files: generated/<model>_nonlinear.c (the axle poses of the
 * model's contacts and their Jacobian) and generated/wheel_rail.c (each contact's forces
 * under each creep law, railsym_wr_forces). This file holds no force formula: it reads
 * the contact geometry's table (channels, the C twin of railsym.nonlinear.geometry),
 * gathers the poses, calls the generated contact forces and sums them with the
 * suspension's. With Options.sensitivity it also carries the variational equations
 * Phi' = J(t, x) Phi along the state (jacobian_times: the state Jacobian assembled from
 * the generated contact Jacobians, railsym_wr_contacts, and the poses' derivatives, as
 * railsym.nonlinear.system.NonlinearVehicle.jacobian does in NumPy). Its structures
 * (Model, Sparse, Watch, Options, Result) and the generated code's sizes are declared
 * once, in railsym/nonlinear/compiled.py, which prints them as C above this file when it
 * builds the library.
 *
 * Sources: the integrator's tableau, error estimate and step-size control as
 * in E. Hairer, S. P. Norsett & G. Wanner, Solving Ordinary Differential Equations I,
 * 2nd ed., Springer 1993, II.4-II.5 (J. R. Dormand & P. J. Prince, J. Comput. Appl. Math.
 * 6 (1980) 19-26), its dense output the fourth-order polynomial of L. F. Shampine, Math.
 * Comp. 46 (1986) 135-150, in the coefficients scipy's RK45 uses.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

extern const int railsym_nl_n_coordinates, railsym_nl_n_contacts;
extern const int railsym_nl_n_jacobian, railsym_nl_n_hessian;
extern const int railsym_nl_jacobian_contact[], railsym_nl_jacobian_pose[];
extern const int railsym_nl_jacobian_coordinate[];
extern const int railsym_nl_hessian_contact[], railsym_nl_hessian_pose[];
extern const int railsym_nl_hessian_row[], railsym_nl_hessian_col[];
void railsym_nl_pose(const double *p, const double *q, double *pose, double *jacobian,
                     double *hessian);

enum { MAX_N = 256, MAX_INPUTS = 256, MAX_DERIVATIVES = 4096 };

static void multiply_add(const Sparse *a, double weight, const double *x, double *out)
{
    for (int i = 0; i < a->rows; ++i) {
        double sum = 0.0;
        for (int k = a->row_start[i]; k < a->row_start[i + 1]; ++k)
            sum += a->value[k] * x[a->column[k]];
        out[i] += weight * sum;
    }
}

static double power_of(double v, int p)
{
    double w = 1.0;
    for (int k = 0; k < (p < 0 ? -p : p); ++k)
        w *= v;
    return p < 0 ? 1.0 / w : w;
}

/* Cubic Hermite interpolation of every channel of contact c at shift y: value, d/dy,
 * d2/dy2 (railsym.nonlinear.geometry.WheelGeometry.evaluate, its NumPy twin). */
static void channels(const Model *m, int c, double y, double *value, double *first,
                     double *second)
{
    const double h = m->grid_step[c];
    const double u = (y - m->grid_start[c]) / h;
    int k = (int)floor(u);
    if (k < 0)
        k = 0;
    if (k > m->nodes - 2)
        k = m->nodes - 2;
    const double t = u - k;
    const double *v0 = m->values + ((long)c * m->nodes + k) * CHANNELS, *v1 = v0 + CHANNELS;
    const double *s0 = m->slopes + ((long)c * m->nodes + k) * CHANNELS, *s1 = s0 + CHANNELS;
    for (int j = 0; j < CHANNELS; ++j) {
        const double d0 = s0[j] * h, d1 = s1[j] * h;
        const double a = 2 * (v0[j] - v1[j]) + d0 + d1, b = 3 * (v1[j] - v0[j]) - 2 * d0 - d1;
        value[j] = v0[j] + t * (d0 + t * (b + t * a));
        first[j] = (d0 + t * (2 * b + 3 * t * a)) / h;
        second[j] = (2 * b + 6 * t * a) / (h * h);
    }
}

/* channels() for the tests that compare it with its NumPy twin. */
void railsym_nl_channels(const Model *m, int c, double y, double *value, double *first,
                         double *second)
{
    channels(m, c, y, value, first, second);
}

/* Value and slope (d/ds) of channel `channel` of the track record at distance s. */
static void record_at(const Model *m, int channel, double s, double *value, double *slope)
{
    const int n = m->record_samples;
    const double u = s / m->record_step;
    *value = *slope = 0.0;
    if (!(u >= 0.0 && u <= n - 1))
        return;
    int k = (int)floor(u);
    if (k > n - 2)
        k = n - 2;
    const double t = u - k, *r = m->record + (long)channel * n;
    const double p0 = r[k > 0 ? k - 1 : 0], p1 = r[k], p2 = r[k + 1];
    const double p3 = r[k + 2 < n ? k + 2 : n - 1];
    const double m0 = 0.5 * (p2 - p0), m1 = 0.5 * (p3 - p1);
    const double a = 2 * (p1 - p2) + m0 + m1, b = 3 * (p2 - p1) - 2 * m0 - m1;
    *value = p1 + t * (m0 + t * (b + t * a));
    *slope = (m0 + t * (2 * b + 3 * t * a)) / m->record_step;
}

/* Value and slope (d/dd) of channel j of the curve record at distance run d: cubic
 * Hermite on the samples' values and slopes, held at the ends (CurveRecord.at, its NumPy
 * twin). */
static void curve_at(const Model *m, int j, double d, double *value, double *slope)
{
    const int n = m->curve_samples;
    const double h = m->curve_step;
    double u = d / h;
    u = u < 0.0 ? 0.0 : u > n - 1 ? n - 1 : u;
    int k = (int)floor(u);
    if (k > n - 2)
        k = n - 2;
    const double t = u - k, *v = m->curve_values + (long)j * n, *s = m->curve_slopes + (long)j * n;
    const double d0 = s[k] * h, d1 = s[k + 1] * h;
    const double a = 2 * (v[k] - v[k + 1]) + d0 + d1, b = 3 * (v[k + 1] - v[k]) - 2 * d0 - d1;
    *value = v[k] + t * (d0 + t * (b + t * a));
    *slope = (d0 + t * (2 * b + 3 * t * a)) / h;
}

/* force += F_d(V) xi_c + F_v(V) xi_c' of the curve inputs at `distance` (their rates
 * V d/dd): NonlinearVehicle._curve_force. */
static void curve_force(const Model *m, double distance, double speed, double *force)
{
    double xc[MAX_INPUTS], xc_rate[MAX_INPUTS];
    for (int j = 0; j < m->curve_inputs; ++j) {
        curve_at(m, j, distance, xc + j, xc_rate + j);
        xc_rate[j] *= speed;
    }
    for (int k = 0; k < m->curve_displacement_terms; ++k)
        multiply_add(m->curve_displacement + k, power_of(speed, m->curve_displacement[k].power),
                     xc, force);
    for (int k = 0; k < m->curve_velocity_terms; ++k)
        multiply_add(m->curve_velocity + k, power_of(speed, m->curve_velocity[k].power), xc_rate,
                     force);
}

/* The rail under contact c (vertical, its rate, lateral, its rate, the track frame's turn
 * rate) at `distance`: the track record's and the curve's, or 0 on smooth straight
 * track. */
static void rail_under(const Model *m, int c, double distance, double speed, double *rail)
{
    /* the irregularity's four channels, then the frame's turn rate (0: straight track) */
    for (int k = 0; k < RAIL_CHANNELS; ++k)
        rail[k] = 0.0;
    if (m->curve_samples > 0) {
        double slope;
        curve_at(m, m->curve_inputs + c, distance, rail + RAIL_CHANNELS - 1, &slope);
        rail[RAIL_CHANNELS - 1] *= speed;
    }
    if (m->record == 0 || m->record_samples <= 0)
        return;
    const double at = distance - m->rail_delay[c];
    record_at(m, m->rail_vertical[c], at, rail, rail + 1);
    record_at(m, m->rail_lateral[c], at, rail + 2, rail + 3);
    rail[1] *= speed, rail[3] *= speed;
}

/* Contact c's channels at `shift`, its points' one after the other (a wheel on two points:
 * its tread's rows c, its flange's contacts + c), and its constants. */
static const double *contact_channels(const Model *m, int c, double shift, double *value,
                                      double *first, double *second)
{
    channels(m, c, shift, value, first, second);
    if (m->points == 1)
        return m->contact_constants + (long)c * WHEEL_RAIL_CONSTANTS;
    channels(m, m->contacts + c, shift, value + CHANNELS, first + CHANNELS, second + CHANNELS);
    return m->contact_constants + (long)c * TWO_POINT_CONSTANTS;
}

/* The generalised forces conjugate to the pose of contact c: the generated forces of the
 * model's creep law (generated/wheel_rail.c) at the channels read on its rail. */
static void contact_load(const Model *m, int c, const double *pose, const double *rate,
                         const double *rail, double speed, double *load, Watch *watch)
{
    double value[2 * CHANNELS], first[2 * CHANNELS], second[2 * CHANNELS], out[POSE + 1];
    const double shift = pose[1] - rail[2]; /* on the wheel's rail */
    const double *constants = contact_channels(m, c, shift, value, first, second);
    (m->points == 1 ? railsym_wr_forces : railsym_wr_two_point_forces)[m->law](
        pose, rate, rail, value, first, second, constants, speed, m->law_parameters, out);
    memcpy(load, out, sizeof(double) * POSE);
    watch->normal[c] = out[POSE], watch->shift[c] = shift;
}

/* x' = f(t, x); the watch gets each contact's unclipped normal force and shift. */
int railsym_nl_derivative(const Model *m, double t, const double *x, double *dx, Watch *watch)
{
    const int n = m->n, nc = m->contacts;
    double pose[MAX_CONTACTS * POSE], rate[MAX_CONTACTS * POSE], load[POSE];
    double jacobian[MAX_DERIVATIVES], hessian[MAX_DERIVATIVES], force[MAX_N];
    double xi[MAX_INPUTS], xi_rate[MAX_INPUTS];
    if (n > MAX_N || nc > MAX_CONTACTS || m->inputs > MAX_INPUTS || m->curve_inputs > MAX_INPUTS ||
        railsym_nl_n_jacobian > MAX_DERIVATIVES || railsym_nl_n_hessian > MAX_DERIVATIVES)
        return -1;
    const double *q = x, *qd = x + n;
    const double speed = m->speed_start + m->speed_slope * t;
    const double distance = m->speed_start * t + 0.5 * m->speed_slope * t * t;
    /* the generated pose writes only the entries that can be nonzero (no Z or roll on a
     * contact whose body has no such coordinate): the others are 0, not what the stack
     * held from an earlier call, perhaps of another model */
    memset(pose, 0, sizeof(double) * nc * POSE);
    railsym_nl_pose(m->parameters, q, pose, jacobian, hessian);
    memset(rate, 0, sizeof(double) * nc * POSE);
    for (int k = 0; k < railsym_nl_n_jacobian; ++k)
        rate[railsym_nl_jacobian_contact[k] * POSE + railsym_nl_jacobian_pose[k]] +=
            jacobian[k] * qd[railsym_nl_jacobian_coordinate[k]];
    const int excited = m->record != 0 && m->record_samples > 0;
    for (int k = 0; excited && k < m->inputs; ++k) {
        record_at(m, m->input_channel[k], distance - m->input_delay[k], xi + k, xi_rate + k);
        xi_rate[k] *= speed;
    }
    for (int i = 0; i < n; ++i)
        force[i] = -m->static_load_force[i];
    double contact_force[MAX_CONTACTS * POSE];
    for (int c = 0; c < nc; ++c) {
        double rail[RAIL_CHANNELS];
        rail_under(m, c, distance, speed, rail);
        contact_load(m, c, pose + c * POSE, rate + c * POSE, rail, speed, load, watch);
        memcpy(contact_force + c * POSE, load, sizeof(load));
    }
    for (int k = 0; k < railsym_nl_n_jacobian; ++k)
        force[railsym_nl_jacobian_coordinate[k]] +=
            jacobian[k] * contact_force[railsym_nl_jacobian_contact[k] * POSE +
                                        railsym_nl_jacobian_pose[k]];
    for (int k = 0; k < m->damping_terms; ++k)
        multiply_add(m->damping + k, -power_of(speed, m->damping[k].power), qd, force);
    for (int k = 0; k < m->stiffness_terms; ++k)
        multiply_add(m->stiffness + k, -power_of(speed, m->stiffness[k].power), q, force);
    if (excited) {
        multiply_add(m->input_displacement, 1.0, xi, force);
        multiply_add(m->input_velocity, 1.0, xi_rate, force);
    }
    if (m->curve_samples > 0)
        curve_force(m, distance, speed, force);
    memcpy(dx, qd, sizeof(double) * n);
    memset(dx + n, 0, sizeof(double) * n);
    multiply_add(m->mass_inverse, 1.0, force, dx + n);
    return 0;
}

/* The same evaluation `repeats` times: timing the right-hand side without the caller's
 * per-call overhead (benchmarks/run.py). */
int railsym_nl_repeat(const Model *m, double t, const double *x, double *dx, long repeats)
{
    Watch watch;
    int code = 0;
    for (long k = 0; k < repeats && code == 0; ++k)
        code = railsym_nl_derivative(m, t, x, dx, &watch);
    return code;
}

/* ------------------------------------------------------------ variational equations */

/* y += a x over n entries. */
static void axpy(long n, double a, const double *restrict x, double *restrict y)
{
    for (long i = 0; i < n; ++i)
        y[i] += a * x[i];
}

/* out += weight A z, for z with `columns` columns (row-major). */
static void sparse_times(const Sparse *a, double weight, const double *z, int columns,
                         double *out)
{
    for (int i = 0; i < a->rows; ++i)
        for (int k = a->row_start[i]; k < a->row_start[i + 1]; ++k)
            axpy(columns, weight * a->value[k], z + (long)a->column[k] * columns,
                 out + (long)i * columns);
}

/* Each contact's load and its d load / d (pose, rates, rail) at (t, q, q'), by the
 * generated contact of the model's law (railsym_wr_contacts), with the poses' Jacobian and
 * Hessian entries (the generated railsym_nl_pose). */
static void linearised_contacts(const Model *m, double t, const double *x, double *jacobian,
                                double *hessian, double *load, double *local)
{
    const int n = m->n, nc = m->contacts;
    double pose[MAX_CONTACTS * POSE], rate[MAX_CONTACTS * POSE];
    const double speed = m->speed_start + m->speed_slope * t;
    const double distance = m->speed_start * t + 0.5 * m->speed_slope * t * t;
    memset(pose, 0, sizeof(double) * nc * POSE);
    railsym_nl_pose(m->parameters, x, pose, jacobian, hessian);
    memset(rate, 0, sizeof(double) * nc * POSE);
    for (int k = 0; k < railsym_nl_n_jacobian; ++k)
        rate[railsym_nl_jacobian_contact[k] * POSE + railsym_nl_jacobian_pose[k]] +=
            jacobian[k] * x[n + railsym_nl_jacobian_coordinate[k]];
    for (int c = 0; c < nc; ++c) {
        double rail[RAIL_CHANNELS], value[2 * CHANNELS], first[2 * CHANNELS];
        double second[2 * CHANNELS], out[OUTPUTS > TWO_POINT_OUTPUTS ? OUTPUTS : TWO_POINT_OUTPUTS];
        rail_under(m, c, distance, speed, rail);
        const double *constants =
            contact_channels(m, c, pose[c * POSE + 1] - rail[2], value, first, second);
        (m->points == 1 ? railsym_wr_contacts : railsym_wr_two_point_contacts)[m->law](
            pose + c * POSE, rate + c * POSE, rail, value, first, second, constants, speed,
            m->law_parameters, out, local + (long)c * POSE * WHEEL_RAIL_INPUTS);
        memcpy(load + c * POSE, out, sizeof(double) * POSE);
    }
}

/* out = J(t, x) z for z of 2n rows and `columns` columns (row-major): the variational
 * equations' right-hand side, J = [0 I; M^-1 (dQ/dq - K_s), M^-1 (dQ/dq' - C_s)] with Q =
 * J_c(q)' load the contacts' generalised forces, through each contact's pose (J_c, and
 * for a pose not linear in q its Hessian H), its rates (J_c q', whose q-derivative is H q')
 * and the generated d load / d (pose, rates): NonlinearVehicle.jacobian, its NumPy twin.
 * `work` holds (n + 3 contacts POSE) columns doubles. */
static void jacobian_times(const Model *m, double t, const double *x, const double *z,
                           int columns, double *out, double *work)
{
    const int n = m->n, rows = m->contacts * POSE;
    double jacobian[MAX_DERIVATIVES], hessian[MAX_DERIVATIVES], load[MAX_CONTACTS * POSE];
    double local[MAX_CONTACTS * POSE * WHEEL_RAIL_INPUTS];
    int active[MAX_CONTACTS * POSE] = {0}; /* the pose entries that move with q */
    linearised_contacts(m, t, x, jacobian, hessian, load, local);
    const long width = columns;
    const double *zq = z, *zqd = z + n * width, *qd = x + n;
    double *force = work, *by_pose = force + n * width, *by_rate = by_pose + rows * width;
    double *by_load = by_rate + rows * width;
    memset(work, 0, sizeof(double) * (n + 3 * rows) * width);
    for (int k = 0; k < railsym_nl_n_jacobian; ++k) {
        const int r = railsym_nl_jacobian_contact[k] * POSE + railsym_nl_jacobian_pose[k];
        const int j = railsym_nl_jacobian_coordinate[k];
        active[r] = 1;
        axpy(width, jacobian[k], zq + j * width, by_pose + r * width);
        axpy(width, jacobian[k], zqd + j * width, by_rate + r * width);
    }
    for (int k = 0; k < railsym_nl_n_hessian; ++k) {
        const int r = railsym_nl_hessian_contact[k] * POSE + railsym_nl_hessian_pose[k];
        const int i = railsym_nl_hessian_row[k], j = railsym_nl_hessian_col[k];
        active[r] = 1;
        axpy(width, hessian[k] * qd[j], zq + i * width, by_rate + r * width);
        if (i != j)
            axpy(width, hessian[k] * qd[i], zq + j * width, by_rate + r * width);
    }
    for (int r = 0; r < rows; ++r) {
        const int first = r - r % POSE; /* the contact's first pose row */
        const double *l = local + (long)r * WHEEL_RAIL_INPUTS;
        for (int b = 0; active[r] && b < POSE; ++b) {
            if (!active[first + b])
                continue;
            if (l[b] != 0.0)
                axpy(width, l[b], by_pose + (first + b) * width, by_load + r * width);
            if (l[POSE + b] != 0.0)
                axpy(width, l[POSE + b], by_rate + (first + b) * width, by_load + r * width);
        }
    }
    for (int k = 0; k < railsym_nl_n_jacobian; ++k) {
        const int r = railsym_nl_jacobian_contact[k] * POSE + railsym_nl_jacobian_pose[k];
        axpy(width, jacobian[k], by_load + r * width,
             force + railsym_nl_jacobian_coordinate[k] * width);
    }
    for (int k = 0; k < railsym_nl_n_hessian; ++k) { /* the load's work on the pose's curvature */
        const double w = hessian[k] *
                         load[railsym_nl_hessian_contact[k] * POSE + railsym_nl_hessian_pose[k]];
        const int i = railsym_nl_hessian_row[k], j = railsym_nl_hessian_col[k];
        axpy(width, w, zq + j * width, force + i * width);
        if (i != j)
            axpy(width, w, zq + i * width, force + j * width);
    }
    const double speed = m->speed_start + m->speed_slope * t;
    for (int k = 0; k < m->damping_terms; ++k)
        sparse_times(m->damping + k, -power_of(speed, m->damping[k].power), zqd, columns, force);
    for (int k = 0; k < m->stiffness_terms; ++k)
        sparse_times(m->stiffness + k, -power_of(speed, m->stiffness[k].power), zq, columns,
                     force);
    memcpy(out, zqd, sizeof(double) * n * width);
    memset(out + n * width, 0, sizeof(double) * n * width);
    sparse_times(m->mass_inverse, 1.0, force, columns, out + n * width);
}

/* J(t, x) whole, (2n x 2n) row-major, by jacobian_times on the identity: for the tests
 * that compare it with NonlinearVehicle.jacobian. -1 where the model is too large. */
int railsym_nl_jacobian(const Model *m, double t, const double *x, double *out)
{
    const int size = 2 * m->n;
    if (size > 2 * MAX_N || m->contacts > MAX_CONTACTS)
        return -1;
    double *identity = calloc((size_t)size * size + (m->n + 3L * m->contacts * POSE) * size,
                              sizeof(double));
    if (!identity)
        return -1;
    for (int i = 0; i < size; ++i)
        identity[(long)i * size + i] = 1.0;
    jacobian_times(m, t, x, identity, size, out, identity + (long)size * size);
    free(identity);
    return 0;
}

/* ------------------------------------------------------------------ integration */

/* Dormand-Prince 5(4) (Hairer, Norsett & Wanner 1993, table II.5.2). */
static const double C[7] = {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1};
static const double A[7][6] = {
    {0},
    {1.0 / 5},
    {3.0 / 40, 9.0 / 40},
    {44.0 / 45, -56.0 / 15, 32.0 / 9},
    {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
    {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
    {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84},
};
static const double E[7] = {71.0 / 57600,  0, -71.0 / 16695, 71.0 / 1920, -17253.0 / 339200,
                            22.0 / 525, -1.0 / 40};
/* Dense output y(t + th) = y + h sum_i k_i sum_j P[i][j] th^(j+1) (scipy's RK45). */
static const double P[7][4] = {
    {1, -8048581381.0 / 2820520608, 8663915743.0 / 2820520608, -12715105075.0 / 11282082432},
    {0, 0, 0, 0},
    {0, 131558114200.0 / 32700410799, -68118460800.0 / 10900136933,
     87487479700.0 / 32700410799},
    {0, -1754552775.0 / 470086768, 14199869525.0 / 1410260304, -10690763975.0 / 1880347072},
    {0, 127303824393.0 / 49829197408, -318862633887.0 / 49829197408,
     701980252875.0 / 199316789632},
    {0, -282668133.0 / 205662961, 2019193451.0 / 616988883, -1453857185.0 / 822651844},
    {0, 40617522.0 / 29380423, -110615467.0 / 29380423, 69997945.0 / 29380423},
};

/* The first watched quantity that crossed its limit: 1 lift, 2 geometry (or 0). */
static int diverged(const Model *m, const Watch *w, int *contact)
{
    for (int c = 0; c < m->contacts; ++c) {
        const double low = m->grid_start[c], high = low + m->grid_step[c] * (m->nodes - 1);
        const long stride = m->points == 1 ? WHEEL_RAIL_CONSTANTS : TWO_POINT_CONSTANTS;
        const double stiffness = m->contact_constants[c * stride + CONSTANT_TRACK_STIFFNESS];
        if (stiffness > 0.0 && !(w->normal[c] > 0.0)) {
            *contact = c;
            return 1;
        }
        if (!(w->shift[c] >= low && w->shift[c] <= high)) {
            *contact = c;
            return 2;
        }
    }
    return 0;
}

static int all_finite(const double *x, int size)
{
    for (int i = 0; i < size; ++i)
        if (!isfinite(x[i]))
            return 0;
    return 1;
}

static void sample(int size, const double *y, double h, double (*k)[2 * MAX_N], double th,
                   double *out)
{
    double w[7];
    for (int i = 0; i < 7; ++i)
        w[i] = h * th * (P[i][0] + th * (P[i][1] + th * (P[i][2] + th * P[i][3])));
    for (int j = 0; j < size; ++j) {
        double sum = y[j];
        for (int i = 0; i < 7; ++i)
            sum += w[i] * k[i][j];
        out[j] = sum;
    }
}

/* Phi over one accepted step from t (h): the step's own stages ys[0..6] (ys[6] the new
 * state) applied to Phi' = J Phi, so that Phi is the exact derivative of the step as taken
 * (on a given grid, of the map whose fixed point Newton's method seeks). kz[0] holds
 * J(t, ys[0]) Phi on entry and J(t + h, ys[6]) Phi on return (first same as last); kz has
 * 7 matrices, zs one, work jacobian_times's. */
static void variational_step(const Model *m, double t, double h, double (*ys)[2 * MAX_N],
                             double *phi, double *kz, double *zs, double *work)
{
    const int size = 2 * m->n;
    const long cells = (long)size * size;
    for (int s = 1; s < 7; ++s) {
        double w[6];
        for (int i = 0; i < s; ++i)
            w[i] = h * A[s][i];
        for (long j = 0; j < cells; ++j) { /* zs = phi + h sum_i A[s][i] kz[i], one pass */
            double sum = phi[j];
            for (int i = 0; i < s; ++i)
                sum += w[i] * kz[i * cells + j];
            zs[j] = sum;
        }
        if (s < 6)
            jacobian_times(m, t + C[s] * h, ys[s], zs, size, kz + s * cells, work);
    }
    memcpy(phi, zs, sizeof(double) * cells);
    jacobian_times(m, t + h, ys[6], phi, size, kz, work);
}

/* Integrate from t_out[0] (x: the state there; on return the last state) to
 * t_out[n_out - 1], writing the state at each t_out (increasing) into x_out; stops at the
 * first divergence (result->status, ->time, ->contact; samples written up to it). With
 * o->sensitivity (2n x 2n, row-major: Phi(t_out[0]) in, Phi at the last state out) the
 * variational equations go along, on the same steps (variational_step). */
int railsym_nl_integrate(const Model *m, double *x, int n_out, const double *t_out,
                         double *x_out, const Options *o, Result *result)
{
    const int size = 2 * m->n;
    double k[7][2 * MAX_N], ys[7][2 * MAX_N]; /* the stages' slopes and states */
    double y[2 * MAX_N], trial[2 * MAX_N];
    double *kz = 0, *zs = 0, *work = 0;
    Watch watch, end_watch;
    memset(result, 0, sizeof(*result));
    if (size > 2 * MAX_N || n_out < 1)
        return -1;
    const double t_end = t_out[n_out - 1];
    double t = t_out[0], h = o->first_step;
    memcpy(y, x, sizeof(double) * size);
    if (railsym_nl_derivative(m, t, y, k[0], &watch) != 0)
        return -1;
    const long cells = (long)size * size;
    if (o->sensitivity) {
        kz = malloc(sizeof(double) * (8 * cells + (m->n + 3L * m->contacts * POSE) * size));
        if (!kz)
            return -1;
        zs = kz + 7 * cells, work = zs + cells;
        jacobian_times(m, t, y, o->sensitivity, size, kz, work);
    }
    result->evaluations = 1;
    memcpy(x_out, y, sizeof(double) * size);
    int next = 1;
    while (next < n_out) {
        if (result->steps + result->rejected >= o->max_steps) {
            result->status = 4;
            break;
        }
        const int fixed = o->fixed && o->steps;
        if (fixed) {
            if (result->steps >= o->n_steps)
                break;
            h = result->steps == o->n_steps - 1 ? t_end - t : o->steps[result->steps];
        } else if (h > o->max_step)
            h = o->max_step;
        if (t + h > t_end)
            h = t_end - t;
        memcpy(ys[0], y, sizeof(double) * size);
        for (int s = 1; s < 7; ++s) {
            for (int j = 0; j < size; ++j) {
                double sum = y[j];
                for (int i = 0; i < s; ++i)
                    sum += h * A[s][i] * k[i][j];
                ys[s][j] = sum;
            }
            railsym_nl_derivative(m, t + C[s] * h, ys[s], k[s], &end_watch);
        }
        result->evaluations += 6;
        memcpy(trial, ys[6], sizeof(double) * size); /* row 7 of A: the fifth-order step */
        double err = 0.0;
        if (fixed) { /* the given step is taken: no estimate, no rejection */
            if (!all_finite(trial, size)) {
                result->status = 3, result->time = t;
                break;
            }
        } else {
            for (int j = 0; j < size; ++j) {
                double e = 0.0;
                for (int i = 0; i < 7; ++i)
                    e += E[i] * k[i][j];
                const double scale = o->atol[j] + o->rtol * fmax(fabs(y[j]), fabs(trial[j]));
                err += (h * e / scale) * (h * e / scale);
            }
            err = sqrt(err / size);
        }
        if (!isfinite(err) || !all_finite(trial, size)) {
            if (h < 1e-12) {
                result->status = 3, result->time = t;
                break;
            }
            h *= 0.2, result->rejected++;
            continue;
        }
        const double factor = err == 0.0 ? 5.0 : fmin(5.0, fmax(0.2, 0.9 * pow(err, -0.2)));
        if (err > 1.0) {
            h *= fmax(0.2, factor), result->rejected++;
            continue;
        }
        /* accepted: samples inside (t, t + h], then the divergence checks at t + h */
        int contact = 0;
        const int why = diverged(m, &end_watch, &contact);
        while (next < n_out && t_out[next] <= t + h * (1 + 1e-12)) {
            if (why && t_out[next] > t + h * (1 - 1e-12))
                break;
            sample(size, y, h, k, (t_out[next] - t) / h, x_out + (long)next * size);
            next++;
        }
        if (o->steps && !fixed && result->steps < o->n_steps)
            o->steps[result->steps] = h;
        result->steps++;
        if (why) {
            result->status = why, result->contact = contact, result->time = t + h;
            memcpy(y, trial, sizeof(double) * size);
            break;
        }
        if (o->sensitivity)
            variational_step(m, t, h, ys, o->sensitivity, kz, zs, work);
        t += h;
        memcpy(y, trial, sizeof(double) * size);
        memcpy(k[0], k[6], sizeof(double) * size); /* first same as last */
        h *= factor;
    }
    result->samples = next;
    result->step = h;
    memcpy(x, y, sizeof(double) * size);
    free(kz);
    return 0;
}
