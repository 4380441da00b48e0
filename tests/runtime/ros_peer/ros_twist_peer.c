/* A stand-alone DDS program that speaks geometry_msgs/msg/Twist as ROS 2 does, knowing only
 * the ROS 2 type name and layout (Twist.idl beside it), not cotrack's code. It plays a ROS 2
 * node in tests/runtime/ros_peer_test.cpp, built twice: with idlc's type information and
 * without it (-t, like rmw_cyclonedds).
 *
 *   ros_twist_peer sub DOMAIN TOPIC COUNT TIMEOUT_S
 *       subscribes with ROS 2's default QoS (reliable, volatile, keep-last 10), prints each
 *       sample as "twist LX LY LZ AX AY AZ" (%.17g) and exits 0 after COUNT of them,
 *       3 on time-out.
 *   ros_twist_peer pub DOMAIN TOPIC LX AZ DURATION_S
 *       publishes (LX, 0, 0, 0, 0, AZ) with ROS 2's default QoS every 10 ms for DURATION_S,
 *       exits 0.
 * The environment's CYCLONEDDS_URI applies (the tests give it the loopback file). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "Twist.h"

static dds_qos_t* ros_default_qos(void) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 10);
  return q;
}

static int usage(void) {
  fprintf(stderr, "usage: ros_twist_peer sub DOMAIN TOPIC COUNT TIMEOUT_S | pub DOMAIN TOPIC LX AZ DURATION_S\n");
  return 2;
}

int main(int argc, char** argv) {
  if (argc != 6 && argc != 7) return usage();
  const int sub = strcmp(argv[1], "sub") == 0;
  if (!sub && strcmp(argv[1], "pub") != 0) return usage();
  const dds_entity_t participant = dds_create_participant((dds_domainid_t)atoi(argv[2]), NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "ros_twist_peer: no participant: %s\n", dds_strretcode(participant));
    return 1;
  }
  const dds_entity_t topic = dds_create_topic(participant, &geometry_msgs_msg_dds__Twist__desc, argv[3], NULL, NULL);
  if (topic < 0) {
    fprintf(stderr, "ros_twist_peer: no topic: %s\n", dds_strretcode(topic));
    return 1;
  }
  dds_qos_t* qos = ros_default_qos();
  int status = 0;
  if (sub) {
    if (argc != 6) return usage();
    const long count = atol(argv[4]);
    const dds_time_t deadline = dds_time() + (dds_time_t)(atof(argv[5]) * 1e9);
    const dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
    const dds_entity_t ws = dds_create_waitset(participant);
    const dds_entity_t rc = dds_create_readcondition(reader, DDS_ANY_STATE);
    dds_waitset_attach(ws, rc, 0);
    printf("ready\n");
    fflush(stdout);
    long got = 0;
    status = 3;
    while (got < count && dds_time() < deadline) {
      dds_waitset_wait(ws, NULL, 0, DDS_MSECS(50));
      geometry_msgs_msg_dds__Twist_ sample;
      void* ptr = &sample;
      dds_sample_info_t info;
      while (got < count && dds_take(reader, &ptr, &info, 1, 1) == 1) {
        if (!info.valid_data) continue;
        printf("twist %.17g %.17g %.17g %.17g %.17g %.17g\n", sample.linear.x, sample.linear.y, sample.linear.z,
               sample.angular.x, sample.angular.y, sample.angular.z);
        fflush(stdout);
        ++got;
      }
    }
    if (got >= count) status = 0;
  } else {
    if (argc != 7) return usage();
    const dds_entity_t writer = dds_create_writer(participant, topic, qos, NULL);
    geometry_msgs_msg_dds__Twist_ sample;
    memset(&sample, 0, sizeof sample);
    sample.linear.x = atof(argv[4]);
    sample.angular.z = atof(argv[5]);
    const dds_time_t end = dds_time() + (dds_time_t)(atof(argv[6]) * 1e9);
    while (dds_time() < end) {
      dds_write(writer, &sample);
      dds_sleepfor(DDS_MSECS(10));
    }
  }
  dds_delete_qos(qos);
  dds_delete(participant);
  return status;
}
