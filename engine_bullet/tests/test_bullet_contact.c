/* Contact scenarios of the Bullet runner (issue 5: ice and seabed, the same bars as ODE's): the
 * shared test of tests/engine_contact.c on ss_bullet_runner_*. Contact force: the normal impulses
 * / dt over the hull's manifolds along the world up; penetration by the shared libccd ruler. */
#include "engine_contact.h"
#include "subsim_bullet_runner.h"

static int contacts(void *r, ssContactStats *out, ssError *err)
{
    (void)err;
    return ss_bullet_runner_contacts(r, out);
}

int main(int argc, char **argv)
{
    /* Bullet: the contact's impulse already acts in the step whose collision pass finds it */
    const ContactEngine e = {"bullet", ss_bullet_runner_create, ss_bullet_runner_destroy, ss_bullet_runner_step,
                             ss_bullet_runner_time, ss_bullet_runner_state, ss_bullet_runner_loads, contacts,
                             ss_bullet_runner_contact_now, NULL, 1};
    return contact_tests_main(&e, argc, argv);
}
