/* The floor of a sync round with a process per agent: an rcl (C) node that does nothing
 * but the coupling exchange of netmrac's sync mode.
 *
 * Built and driven by benchmarks/bench_rcl_floor.py (gcc against the rcl headers and
 * libraries that the ros-jazzy wheels install into the venv). Each process is one agent
 * i: it publishes /agent_<i>/y (sensor_msgs/JointState, the CDR bytes of netmrac's own y
 * sample, passed in as hex) and subscribes to its in-neighbours' y. Round k: wait until
 * every in-neighbour's y(k) is in, spin --work-us microseconds (the place of the
 * mathematics), publish y(k+1). Round numbers travel in header.stamp.sec. Same QoS as
 * netmrac's sync coupling: reliable, keep-last, volatile.
 *
 * Protocol with the driver (stdin/stdout, one line each): READY once every endpoint is
 * matched; GO starts round 0; DONE <cpu_s> <wall_s> <wakeups> after the last round (CPU of
 * the whole process, all threads, from round 0 to the end); STOP ends the process.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/resource.h>

#include <rcl/rcl.h>
#include <rcl/wait.h>
#include <rmw/rmw.h>
#include <rmw/serialized_message.h>
#include <rosidl_runtime_c/message_type_support_struct.h>
#include <rosidl_typesupport_interface/macros.h>

const rosidl_message_type_support_t *
ROSIDL_TYPESUPPORT_INTERFACE__MESSAGE_SYMBOL_NAME(rosidl_typesupport_c, sensor_msgs, msg,
                                                  JointState)(void);

#define CHECK(call) do { rcl_ret_t rc_ = (call); if (rc_ != RCL_RET_OK) { \
    fprintf(stderr, "floor_agent: %s failed: %s\n", #call, rcutils_get_error_string().str); \
    exit(1); } } while (0)
#define MAX_IN 64
#define STAMP_OFFSET 4          /* after the 4-byte CDR encapsulation header */

static double now_s(int clock) {
  struct timespec ts; clock_gettime(clock, &ts); return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double process_cpu_s(void) {
  struct rusage ru; getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec + ru.ru_stime.tv_sec
         + 1e-6 * ru.ru_stime.tv_usec;
}

static size_t from_hex(const char *hex, uint8_t *out, size_t cap) {
  size_t n = strlen(hex) / 2;
  if (n > cap) { fprintf(stderr, "floor_agent: template too long\n"); exit(2); }
  for (size_t i = 0; i < n; i++) { unsigned v; sscanf(hex + 2 * i, "%2x", &v); out[i] = v; }
  return n;
}

static void busy(double us) {
  if (us <= 0) return;
  double end = now_s(CLOCK_THREAD_CPUTIME_ID) + 1e-6 * us;
  while (now_s(CLOCK_THREAD_CPUTIME_ID) < end) {}
}

int main(int argc, char **argv) {
  /* floor_agent ID ROUNDS WORK_US LISTENERS TEMPLATE_HEX [IN_NEIGHBOUR ...] */
  if (argc < 6) { fprintf(stderr, "usage: floor_agent ID ROUNDS WORK_US LISTENERS HEX [J...]\n");
                  return 2; }
  int id = atoi(argv[1]);
  long rounds = atol(argv[2]);
  double work_us = atof(argv[3]);
  size_t listeners = (size_t)atol(argv[4]);
  uint8_t template_bytes[1024];
  size_t template_len = from_hex(argv[5], template_bytes, sizeof template_bytes);
  int n_in = argc - 6;
  if (n_in > MAX_IN) { fprintf(stderr, "floor_agent: too many in-neighbours\n"); return 2; }
  int in_ids[MAX_IN];
  for (int j = 0; j < n_in; j++) in_ids[j] = atoi(argv[6 + j]);

  rcl_allocator_t alloc = rcl_get_default_allocator();
  rcl_init_options_t init_options = rcl_get_zero_initialized_init_options();
  CHECK(rcl_init_options_init(&init_options, alloc));
  rcl_context_t context = rcl_get_zero_initialized_context();
  CHECK(rcl_init(0, NULL, &init_options, &context));
  char name[64], topic[64];
  snprintf(name, sizeof name, "agent_%d", id);
  rcl_node_t node = rcl_get_zero_initialized_node();
  rcl_node_options_t node_options = rcl_node_get_default_options();
  CHECK(rcl_node_init(&node, name, "", &context, &node_options));
  const rosidl_message_type_support_t *ts =
      ROSIDL_TYPESUPPORT_INTERFACE__MESSAGE_SYMBOL_NAME(rosidl_typesupport_c, sensor_msgs, msg,
                                                        JointState)();
  rmw_qos_profile_t qos = rmw_qos_profile_default;    /* reliable, volatile, keep-last */
  qos.history = RMW_QOS_POLICY_HISTORY_KEEP_LAST;
  qos.depth = 4 * 64 + 16;                            /* netmrac's depth at window 64 */

  rcl_publisher_t pub = rcl_get_zero_initialized_publisher();
  rcl_publisher_options_t pub_options = rcl_publisher_get_default_options();
  pub_options.qos = qos;
  snprintf(topic, sizeof topic, "/agent_%d/y", id);
  CHECK(rcl_publisher_init(&pub, &node, ts, topic, &pub_options));
  rcl_subscription_t subs[MAX_IN];
  for (int j = 0; j < n_in; j++) {
    subs[j] = rcl_get_zero_initialized_subscription();
    rcl_subscription_options_t sub_options = rcl_subscription_get_default_options();
    sub_options.qos = qos;
    snprintf(topic, sizeof topic, "/agent_%d/y", in_ids[j]);
    CHECK(rcl_subscription_init(&subs[j], &node, ts, topic, &sub_options));
  }

  /* matched: our writer has every listener, each reader its writer */
  for (;;) {
    size_t count = 0, ok = 1;
    CHECK(rcl_publisher_get_subscription_count(&pub, &count));
    if (count < listeners) ok = 0;
    for (int j = 0; j < n_in && ok; j++) {
      CHECK(rcl_subscription_get_publisher_count(&subs[j], &count));
      if (count < 1) ok = 0;
    }
    if (ok) break;
    struct timespec pause = {0, 10 * 1000 * 1000};
    nanosleep(&pause, NULL);
  }
  printf("READY\n"); fflush(stdout);
  char line[64];
  if (!fgets(line, sizeof line, stdin) || strncmp(line, "GO", 2) != 0) return 1;

  rcl_wait_set_t ws = rcl_get_zero_initialized_wait_set();
  CHECK(rcl_wait_set_init(&ws, (size_t)n_in, 0, 0, 0, 0, 0, &context, alloc));
  rcl_serialized_message_t out = rmw_get_zero_initialized_serialized_message();
  CHECK(rmw_serialized_message_init(&out, template_len, &alloc));
  memcpy(out.buffer, template_bytes, template_len);
  out.buffer_length = template_len;
  rcl_serialized_message_t in = rmw_get_zero_initialized_serialized_message();
  CHECK(rmw_serialized_message_init(&in, 1024, &alloc));
  long heard[MAX_IN];                /* rounds received from each in-neighbour */
  for (int j = 0; j < n_in; j++) heard[j] = 0;
  long wakeups = 0;

  double cpu0 = process_cpu_s(), wall0 = now_s(CLOCK_MONOTONIC);
  int32_t stamp = 0;
  memcpy(out.buffer + STAMP_OFFSET, &stamp, sizeof stamp);
  CHECK(rcl_publish_serialized_message(&pub, &out, NULL));           /* y(0) */
  for (long k = 0; k < rounds; k++) {
    for (;;) {                                  /* every in-neighbour's y(k) */
      int complete = 1;
      for (int j = 0; j < n_in; j++) if (heard[j] <= k) complete = 0;
      if (complete) break;
      CHECK(rcl_wait_set_clear(&ws));
      for (int j = 0; j < n_in; j++) CHECK(rcl_wait_set_add_subscription(&ws, &subs[j], NULL));
      rcl_ret_t rc = rcl_wait(&ws, RCL_S_TO_NS(10));
      if (rc == RCL_RET_TIMEOUT) { fprintf(stderr, "%s: round %ld: nothing heard for 10 s\n",
                                           name, k); return 1; }
      CHECK(rc);
      wakeups++;
      for (int j = 0; j < n_in; j++) {
        if (ws.subscriptions[j] == NULL) continue;
        rmw_message_info_t info;
        while (rcl_take_serialized_message(&subs[j], &in, &info, NULL) == RCL_RET_OK) {
          int32_t kk; memcpy(&kk, in.buffer + STAMP_OFFSET, sizeof kk);
          if (kk != heard[j]) { fprintf(stderr, "%s: from agent_%d round %d, expected %ld\n",
                                        name, in_ids[j], kk, heard[j]); return 1; }
          heard[j] = kk + 1;
        }
      }
    }
    busy(work_us);
    stamp = (int32_t)(k + 1);
    memcpy(out.buffer + STAMP_OFFSET, &stamp, sizeof stamp);
    CHECK(rcl_publish_serialized_message(&pub, &out, NULL));          /* y(k+1) */
  }
  if (rcl_publisher_wait_for_all_acked(&pub, RCL_S_TO_NS(5)) != RCL_RET_OK)
    fprintf(stderr, "%s: not every sample acknowledged within 5 s\n", name);
  printf("DONE %.6f %.6f %ld\n", process_cpu_s() - cpu0, now_s(CLOCK_MONOTONIC) - wall0,
         wakeups);
  fflush(stdout);
  if (!fgets(line, sizeof line, stdin)) return 0;      /* STOP (or the driver is gone) */
  rcl_ret_t rc = rcl_wait_set_fini(&ws);
  rc |= rcl_publisher_fini(&pub, &node);
  for (int j = 0; j < n_in; j++) rc |= rcl_subscription_fini(&subs[j], &node);
  rc |= rcl_node_fini(&node);
  rc |= rcl_shutdown(&context);
  return rc == RCL_RET_OK ? 0 : 1;
}
