/* Contact scenarios of the ODE runner (issue 4: ice and seabed): the shared test of
 * tests/engine_contact.c on ss_ode_runner_*, with the libccd ruler cross-checked against the
 * geometric penetration at every step. */
#include "engine_contact.h"
#include "subsim_ode_runner.h"

static int contacts(void *r, ssContactStats *out, ssError *err) { return ss_ode_runner_contacts(r, out, err); }

static void contact_now(const void *r, double *force, double *pen, int *np)
{
    ss_ode_runner_contact_now(r, force, pen, np, NULL, NULL);
}

int main(int argc, char **argv)
{
    const ContactEngine e = {"ode", ss_ode_runner_create, ss_ode_runner_destroy, ss_ode_runner_step,
                             ss_ode_runner_time, ss_ode_runner_state, ss_ode_runner_loads, contacts,
                             contact_now, ss_ode_runner_penetration_check, 0};
    return contact_tests_main(&e, argc, argv);
}
