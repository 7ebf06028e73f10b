/*
 * qemu_icount.c - a QEMU TCG plugin (qemu-user 7.2, plugin API version 1)
 * that counts the guest's executed instructions and prints the count at
 * each marker call of the CPU calibration harness (cpu_harness.c).
 *
 * A marker is an ecall with a syscall number no Linux port uses
 * (RT_ICOUNT_SYSCALL); QEMU hands every syscall to the plugin's syscall
 * callback with its arguments before it answers -ENOSYS. Arguments: a0 the
 * event (RT_ICOUNT_KERNEL, _PAUSE, _RESUME), a1 the kernel, a2 the items,
 * a3 the inner items.
 * The instructions between a PAUSE and the next RESUME (the harness's
 * stand-in accelerator) are left out. At each KERNEL event the plugin
 * writes "kernel items inner instructions" to the file given as out=FILE: the
 * instructions counted since the previous KERNEL event.
 *
 * Debian ships no qemu-plugin.h: the few declarations used are written out
 * below from QEMU's documented plugin API (docs/devel/tcg-plugins.rst,
 * include/qemu/qemu-plugin.h of QEMU 7.2). Every translation block adds its
 * instruction count to `executed` inline (no call per block).
 */
#include <inttypes.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "rt_icount.h"

/* ---- the QEMU plugin API (version 1) ---- */
typedef uint64_t qemu_plugin_id_t;
typedef struct {
    const char *target_name;
    struct {
        int min, cur;
    } version;
    bool system_emulation;
    union {
        struct {
            int smp_vcpus, max_vcpus;
        } system;
    };
} qemu_info_t;
struct qemu_plugin_tb;
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 };
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb *tb);
typedef void (*qemu_plugin_vcpu_syscall_cb_t)(qemu_plugin_id_t id, unsigned int vcpu_index,
                                              int64_t num, uint64_t a1, uint64_t a2, uint64_t a3,
                                              uint64_t a4, uint64_t a5, uint64_t a6, uint64_t a7,
                                              uint64_t a8);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void *userdata);
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
void qemu_plugin_register_vcpu_tb_exec_inline(struct qemu_plugin_tb *tb, enum qemu_plugin_op op,
                                              void *ptr, uint64_t imm);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *tb);
void qemu_plugin_register_vcpu_syscall_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_syscall_cb_t cb);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void *userdata);
void qemu_plugin_outs(const char *string);

__attribute__((visibility("default"))) int qemu_plugin_version = 1;

/* ---- the counter ---- */
static uint64_t executed;          /* every guest instruction so far */
static uint64_t excluded;          /* of them, between PAUSE and RESUME */
static uint64_t paused_at, last;   /* `executed` at the PAUSE, counted at the last KERNEL */
static bool paused;
static FILE *out;

static void tb_trans(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    (void)id;
    qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &executed,
                                             qemu_plugin_tb_n_insns(tb));
}

static void on_syscall(qemu_plugin_id_t id, unsigned int vcpu, int64_t num, uint64_t a1,
                       uint64_t a2, uint64_t a3, uint64_t a4, uint64_t a5, uint64_t a6, uint64_t a7,
                       uint64_t a8)
{
    (void)id, (void)vcpu, (void)a5, (void)a6, (void)a7, (void)a8;
    if (num != RT_ICOUNT_SYSCALL)
        return;
    if (a1 == RT_ICOUNT_PAUSE && !paused) {
        paused = true;
        paused_at = executed;
    } else if (a1 == RT_ICOUNT_RESUME && paused) {
        paused = false;
        excluded += executed - paused_at;
    } else if (a1 == RT_ICOUNT_KERNEL && !paused) {
        uint64_t counted = executed - excluded;
        fprintf(out, "%" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 "\n", a2, a3, a4, counted - last);
        last = counted;
    }
}

static void at_exit(qemu_plugin_id_t id, void *userdata)
{
    (void)id, (void)userdata;
    if (out && fclose(out) != 0)
        qemu_plugin_outs("qemu_icount: cannot write the output file\n");
    out = NULL;
}

__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id,
                                                               const qemu_info_t *info, int argc,
                                                               char **argv)
{
    (void)info;
    const char *path = NULL;
    for (int i = 0; i < argc; i++)
        if (strncmp(argv[i], "out=", 4) == 0)
            path = argv[i] + 4;
    if (!path) {
        qemu_plugin_outs("qemu_icount: needs out=FILE\n");
        return -1;
    }
    out = fopen(path, "w");
    if (!out) {
        qemu_plugin_outs("qemu_icount: cannot open the output file\n");
        return -1;
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, tb_trans);
    qemu_plugin_register_vcpu_syscall_cb(id, on_syscall);
    qemu_plugin_register_atexit_cb(id, at_exit, NULL);
    return 0;
}
