/* insn_count: a QEMU TCG plugin (qemu-user 7.2, plugin API version 1) that counts the guest
 * instructions a program executes, exactly: every translated block adds its instruction count
 * to one counter each time it runs (an inline add, no callback). Written for
 * scripts/device-cost.sh; Debian ships no qemu-plugin.h, so the few API functions it uses are
 * declared here as in QEMU's include/qemu/qemu-plugin.h (docs/devel/tcg-plugins.rst).
 *
 *   qemu-aarch64 -L /usr/aarch64-linux-gnu -plugin ./insn_count.so,out=FILE PROGRAM ARGS
 *     FILE gets "insns N"; with ...,hot=1 also one line per block start address:
 *     "tb VADDR INSNS EXECUTIONS" (blocks retranslated at one address are summed);
 *     with ...,mark=NUM the guest's system calls number NUM (none on Linux: they fail with
 *     ENOSYS) are markers: each adds "mark A1 A2 INSNS", its first two arguments and the count
 *     so far (the calling block counted whole: through the svc), in the order they ran;
 *     with ...,hot=1,mark=NUM,window=CODE[:CODE...] (up to 8) also "wtb CODE VADDR INSNS
 *     EXECUTIONS HEX" for every translation run between markers with A1 = CODE and A1 = CODE + 1
 *     (every such interval, summed): its executions there and its instruction bytes (code made
 *     at run time, e.g. a JIT's, has no binary to disassemble).
 * Single-threaded guests only (the counters are not atomic). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef uint64_t qemu_plugin_id_t;
typedef struct qemu_info_t qemu_info_t;
struct qemu_plugin_tb;
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 };
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb* tb);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void* userdata);
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb* tb);
uint64_t qemu_plugin_tb_vaddr(const struct qemu_plugin_tb* tb);
void qemu_plugin_register_vcpu_tb_exec_inline(struct qemu_plugin_tb* tb, enum qemu_plugin_op op, void* ptr,
                                              uint64_t imm);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void* userdata);
typedef void (*qemu_plugin_vcpu_syscall_cb_t)(qemu_plugin_id_t id, unsigned int vcpu_index, int64_t num,
                                              uint64_t a1, uint64_t a2, uint64_t a3, uint64_t a4, uint64_t a5,
                                              uint64_t a6, uint64_t a7, uint64_t a8);
void qemu_plugin_register_vcpu_syscall_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_syscall_cb_t cb);
struct qemu_plugin_insn;
struct qemu_plugin_insn* qemu_plugin_tb_get_insn(const struct qemu_plugin_tb* tb, size_t idx);
const void* qemu_plugin_insn_data(const struct qemu_plugin_insn* insn);
size_t qemu_plugin_insn_size(const struct qemu_plugin_insn* insn);

__attribute__((visibility("default"))) int qemu_plugin_version = 1;

static uint64_t total;
static const char* out_path;
static int hot;
/* hot=1: one counter per translation, each allocated on its own (inline ops keep its address) */
#define MAX_WINDOWS 8
struct block {
  uint64_t vaddr, n, count, start[MAX_WINDOWS], window[MAX_WINDOWS];
  size_t nbytes;
  unsigned char* bytes;
};
static struct block** blocks;
static size_t nblocks, cap;
/* mark=NUM: the markers seen, kept until exit (the output is written once) */
static int64_t mark_num = -1;
struct mark { uint64_t a1, a2, insns; };
static struct mark* marks;
static size_t nmarks, mark_cap;
static uint64_t window_codes[MAX_WINDOWS];
static int nwindows;

static void on_trans(qemu_plugin_id_t id, struct qemu_plugin_tb* tb) {
  (void)id;
  const size_t n = qemu_plugin_tb_n_insns(tb);
  qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &total, n);
  if (!hot) return;
  if (nblocks == cap) {
    cap = cap ? cap * 2 : 4096;
    blocks = realloc(blocks, cap * sizeof *blocks);
    if (!blocks) abort();
  }
  struct block* b = calloc(1, sizeof *b);
  if (!b) abort();
  b->vaddr = qemu_plugin_tb_vaddr(tb);
  b->n = n;
  if (nwindows) {
    for (size_t i = 0; i < n; ++i) b->nbytes += qemu_plugin_insn_size(qemu_plugin_tb_get_insn(tb, i));
    b->bytes = malloc(b->nbytes ? b->nbytes : 1);
    if (!b->bytes) abort();
    size_t at = 0;
    for (size_t i = 0; i < n; ++i) {
      const struct qemu_plugin_insn* insn = qemu_plugin_tb_get_insn(tb, i);
      memcpy(b->bytes + at, qemu_plugin_insn_data(insn), qemu_plugin_insn_size(insn));
      at += qemu_plugin_insn_size(insn);
    }
  }
  blocks[nblocks++] = b;
  qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &b->count, 1);
}

static void on_syscall(qemu_plugin_id_t id, unsigned int vcpu, int64_t num, uint64_t a1, uint64_t a2,
                       uint64_t a3, uint64_t a4, uint64_t a5, uint64_t a6, uint64_t a7, uint64_t a8) {
  (void)id, (void)vcpu, (void)a3, (void)a4, (void)a5, (void)a6, (void)a7, (void)a8;
  if (num != mark_num) return;
  if (nmarks == mark_cap) {
    mark_cap = mark_cap ? mark_cap * 2 : 4096;
    marks = realloc(marks, mark_cap * sizeof *marks);
    if (!marks) abort();
  }
  marks[nmarks++] = (struct mark){a1, a2, total};
  for (int w = 0; w < nwindows; ++w) {
    if (a1 == window_codes[w])  /* blocks translated later start from 0 (calloc) */
      for (size_t i = 0; i < nblocks; ++i) blocks[i]->start[w] = blocks[i]->count;
    else if (a1 == window_codes[w] + 1)
      for (size_t i = 0; i < nblocks; ++i) blocks[i]->window[w] += blocks[i]->count - blocks[i]->start[w];
  }
}

static void at_exit(qemu_plugin_id_t id, void* p) {
  (void)id;
  (void)p;
  FILE* f = out_path ? fopen(out_path, "w") : NULL;
  if (!f) f = stderr;
  fprintf(f, "insns %llu\n", (unsigned long long)total);
  for (size_t i = 0; i < nblocks; ++i)
    if (blocks[i]->count)
      fprintf(f, "tb %llx %llu %llu\n", (unsigned long long)blocks[i]->vaddr, (unsigned long long)blocks[i]->n,
              (unsigned long long)blocks[i]->count);
  for (int w = 0; w < nwindows; ++w)
    for (size_t i = 0; i < nblocks; ++i)
      if (blocks[i]->window[w] && blocks[i]->bytes) {
        fprintf(f, "wtb %llu %llx %llu %llu ", (unsigned long long)window_codes[w],
                (unsigned long long)blocks[i]->vaddr, (unsigned long long)blocks[i]->n,
                (unsigned long long)blocks[i]->window[w]);
        for (size_t k = 0; k < blocks[i]->nbytes; ++k) fprintf(f, "%02x", blocks[i]->bytes[k]);
        fputc('\n', f);
      }
  for (size_t i = 0; i < nmarks; ++i)
    fprintf(f, "mark %llu %llu %llu\n", (unsigned long long)marks[i].a1, (unsigned long long)marks[i].a2,
            (unsigned long long)marks[i].insns);
  if (f != stderr) fclose(f);
}

__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t* info,
                                                               int argc, char** argv) {
  (void)info;
  for (int i = 0; i < argc; ++i) {
    if (strncmp(argv[i], "out=", 4) == 0) out_path = argv[i] + 4;
    else if (strcmp(argv[i], "hot=1") == 0) hot = 1;
    else if (strncmp(argv[i], "mark=", 5) == 0) mark_num = strtoll(argv[i] + 5, NULL, 0);
    else if (strncmp(argv[i], "window=", 7) == 0)
      for (char* c = argv[i] + 7; *c && nwindows < MAX_WINDOWS; c += *c == ':')
        window_codes[nwindows++] = strtoull(c, &c, 0);
  }
  if (mark_num >= 0) qemu_plugin_register_vcpu_syscall_cb(id, on_syscall);
  qemu_plugin_register_vcpu_tb_trans_cb(id, on_trans);
  qemu_plugin_register_atexit_cb(id, at_exit, NULL);
  return 0;
}
