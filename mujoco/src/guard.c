/*
 * MuJoCo calls that return instead of ending the process when MuJoCo raises a fatal error.
 *
 * mju_error hands its message to the log handler and, with MuJoCo's default handler, calls exit(): an
 * MJCF whose arena overflows in a step would end the host (a Modelica tool, fmpy, OMSimulator) that loaded
 * the FMU. Each function here installs a thread-local log handler (MuJoCo's _mjPRIVATE_setTlsLogHandler,
 * the mechanism MuJoCo's own Python bindings use for mujoco.FatalError), takes a setjmp, and calls the
 * MuJoCo function directly. On an error the handler copies the message into the caller's buffer and jumps
 * back here, so the function returns 1 instead. Warnings and other messages go on to the handler that was
 * active before (console output unchanged).
 *
 * setjmp/longjmp live in C because the jump must not cross Rust frames: between the setjmp below and the
 * handler's longjmp there are only this function's frame and MuJoCo's engine (C), never a Rust one. The Rust side (src/ffi.rs) calls these functions and
 * nothing else of MuJoCo's stepping.
 *
 * The declarations are MuJoCo 3.17.0's (mujoco.h, mjtype.h), so the wheel's headers are not needed to
 * build; the layout of mjLogMessage is checked against mujoco-rs's bindings of the same version at run
 * time (fosmc_mj_log_message_layout).
 */

#include <setjmp.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

typedef double mjtNum;
typedef struct mjModel_ mjModel;
typedef struct mjData_ mjData;

typedef struct mjLogMessage_ {
  int level;
  int topic;
  char subject[1024];
  const char* body;
  const char* func;
  const char* file;
  int line;
  _Bool timestamp;
} mjLogMessage;

typedef void (*mjfLogHandler)(const mjLogMessage*);

/* mjtLogLevel */
#define FOSMC_mjLOG_ERROR 3

extern mjfLogHandler _mjPRIVATE_setTlsLogHandler(mjfLogHandler handler);
extern mjfLogHandler _mjPRIVATE_getGlobalLogHandler(void);
extern void mj_step(const mjModel* m, mjData* d);
extern void mj_forward(const mjModel* m, mjData* d);
extern void mj_inverseSkip(const mjModel* m, mjData* d, int skipstage, int skipsensor);
extern void mj_resetData(const mjModel* m, mjData* d);
extern void mj_setState(const mjModel* m, mjData* d, const mjtNum* state, int sig);

/* One guarded call on this thread: where to jump, where to write the message, whom to forward to. */
struct guard {
  jmp_buf env;
  char* message;
  size_t length;
  mjfLogHandler forward;
};

/* The guarded call running on this thread. MuJoCo does not call back into this file, so guarded calls do
 * not nest; the outer pointer is restored anyway. */
static _Thread_local struct guard* current = NULL;

static void on_message(const mjLogMessage* msg) {
  struct guard* g = current;
  if (msg->level != FOSMC_mjLOG_ERROR || g == NULL) {
    mjfLogHandler forward = g != NULL ? g->forward : _mjPRIVATE_getGlobalLogHandler();
    if (forward != NULL) {
      forward(msg);
    }
    return;
  }
  if (g->length > 0) {
    /* MuJoCo's subject usually starts with the function's name already; add it only when it does not. */
    const char* func = msg->func;
    int named = func != NULL && strncmp(msg->subject, func, strlen(func)) != 0;
    snprintf(g->message, g->length, "%s%s%.*s%s%s", named ? func : "", named ? ": " : "",
             (int)sizeof(msg->subject), msg->subject, msg->body != NULL ? "\n" : "", msg->body != NULL ? msg->body : "");
  }
  longjmp(g->env, 1);
}

/* Where messages other than errors go during a guarded call: the handler active before it (never this
 * one, which would loop), else MuJoCo's global handler. */
static mjfLogHandler forward_to(mjfLogHandler previous, const struct guard* outer) {
  if (previous == on_message) {
    return outer != NULL ? outer->forward : _mjPRIVATE_getGlobalLogHandler();
  }
  return previous != NULL ? previous : _mjPRIVATE_getGlobalLogHandler();
}

/* Run CALL guarded: 0 when it returned, 1 when MuJoCo raised a fatal error (its text in message). Only
 * `g`, set before the setjmp and not changed after it, and the unchanged `outer` and `previous` are read
 * after a jump back, as setjmp requires of automatic variables. */
#define GUARDED(CALL)                                                          \
  do {                                                                         \
    struct guard g;                                                            \
    struct guard* outer = current;                                             \
    mjfLogHandler previous = _mjPRIVATE_setTlsLogHandler(on_message);          \
    g.message = message;                                                       \
    g.length = length;                                                         \
    g.forward = forward_to(previous, outer);                                   \
    if (length > 0) {                                                          \
      message[0] = '\0';                                                       \
    }                                                                          \
    current = &g;                                                              \
    if (setjmp(g.env) == 0) {                                                  \
      CALL;                                                                    \
      current = outer;                                                         \
      _mjPRIVATE_setTlsLogHandler(previous);                                   \
      return 0;                                                                \
    }                                                                          \
    current = outer;                                                           \
    _mjPRIVATE_setTlsLogHandler(previous);                                     \
    return 1;                                                                  \
  } while (0)

int fosmc_mj_step(const mjModel* m, mjData* d, char* message, size_t length) {
  GUARDED(mj_step(m, d));
}

int fosmc_mj_forward(const mjModel* m, mjData* d, char* message, size_t length) {
  GUARDED(mj_forward(m, d));
}

int fosmc_mj_inverseSkip(const mjModel* m, mjData* d, int skipstage, int skipsensor, char* message, size_t length) {
  GUARDED(mj_inverseSkip(m, d, skipstage, skipsensor));
}

int fosmc_mj_resetData(const mjModel* m, mjData* d, char* message, size_t length) {
  GUARDED(mj_resetData(m, d));
}

int fosmc_mj_setState(const mjModel* m, mjData* d, const mjtNum* state, int sig, char* message, size_t length) {
  GUARDED(mj_setState(m, d, state, sig));
}

/* sizeof and offsets of the mjLogMessage declared here, compared with mujoco-rs's bindings of MuJoCo
 * 3.17.0 before the first model is loaded (src/ffi.rs). */
void fosmc_mj_log_message_layout(size_t out[4]) {
  out[0] = sizeof(mjLogMessage);
  out[1] = offsetof(mjLogMessage, subject);
  out[2] = offsetof(mjLogMessage, func);
  out[3] = offsetof(mjLogMessage, timestamp);
}
