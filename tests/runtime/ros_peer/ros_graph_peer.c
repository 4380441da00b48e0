/* A stand-alone DDS program that looks at a domain as ROS 2's graph tools and a TF listener
 * do, knowing only ROS 2's type names and layouts (RosGraph.idl beside it), not cotrack's
 * code. It plays `ros2 node list` / `ros2 topic info -v` / a tf2 buffer in
 * tests/runtime/ros_graph_test.cpp, built once per Gid size (idlc -D GID_SIZE=16 or 24).
 *
 *   ros_graph_peer DOMAIN TIMEOUT_S MIN_NODES MIN_TF_CHILDREN
 *
 * Reads ros_discovery_info (reliable, transient-local, as rmw), rt/tf (reliable, volatile,
 * depth 100) and rt/tf_static (reliable, transient-local), and DDS's built-in topics
 * DCPSParticipant, DCPSPublication and DCPSSubscription. It stops once the newest
 * ParticipantEntitiesInfo of the participants list MIN_NODES nodes in all, every GID they list
 * is an endpoint the built-in topics announced, and rt/tf and rt/tf_static together have named
 * MIN_TF_CHILDREN child frames; or after TIMEOUT_S (exit 3). Then it prints:
 *   participant GUID USERDATA            (GUID: 32 hex digits; USERDATA as text, '-' if none)
 *   pub|sub GUID TOPIC TYPE              (every endpoint announced, the peer's own included)
 *   info GID                             (GID: 2·GID_SIZE hex digits) and after it
 *     node NAMESPACE NAME / reader GID / writer GID
 *   tf TOPIC PARENT CHILD SEC NANOSEC TX TY TZ QX QY QZ QW RECEIVED_NS   (%.17g; RECEIVED_NS:
 *                                        the system clock when taken)
 * The environment's CYCLONEDDS_URI applies (the tests give it the loopback file). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "RosGraph.h"

#define MAX_ITEMS 4096
#define BATCH 64

struct endpoint {
  unsigned char guid[16];
  int is_pub;
  char topic[128];
  char type[160];
};
struct participant {
  unsigned char guid[16];
  char user_data[256];
};
struct info {
  unsigned char gid[GID_SIZE];
  char* text; /* the printed form of the newest sample */
  size_t nodes;
  size_t n_gids;
  unsigned char (*gids)[GID_SIZE];
};

static struct endpoint endpoints[MAX_ITEMS];
static size_t n_endpoints;
static struct participant participants[256];
static size_t n_participants;
static struct info infos[256];
static size_t n_infos;
static char tf_children[256][128];
static size_t n_tf_children;
static char* tf_text;
static size_t tf_len, tf_cap;

static void hex(char* out, const unsigned char* b, size_t n) {
  for (size_t i = 0; i < n; ++i) sprintf(out + 2 * i, "%02x", b[i]);
  out[2 * n] = '\0';
}

static void append(char** buf, size_t* len, size_t* cap, const char* s) {
  const size_t n = strlen(s);
  if (*len + n + 1 > *cap) {
    *cap = (*len + n + 1) * 2;
    *buf = realloc(*buf, *cap);
  }
  memcpy(*buf + *len, s, n + 1);
  *len += n;
}

static void take_endpoints(dds_entity_t reader, int is_pub) {
  void* samples[BATCH] = {NULL};
  dds_sample_info_t si[BATCH];
  const dds_return_t n = dds_take(reader, samples, si, BATCH, BATCH);
  for (dds_return_t i = 0; i < n; ++i) {
    const dds_builtintopic_endpoint_t* e = samples[i];
    if (!si[i].valid_data || n_endpoints >= MAX_ITEMS) continue;
    struct endpoint* ep = &endpoints[n_endpoints++];
    memcpy(ep->guid, e->key.v, 16);
    ep->is_pub = is_pub;
    snprintf(ep->topic, sizeof ep->topic, "%s", e->topic_name);
    snprintf(ep->type, sizeof ep->type, "%s", e->type_name);
  }
  if (n > 0) dds_return_loan(reader, samples, n);
}

static void take_participants(dds_entity_t reader) {
  void* samples[BATCH] = {NULL};
  dds_sample_info_t si[BATCH];
  const dds_return_t n = dds_take(reader, samples, si, BATCH, BATCH);
  for (dds_return_t i = 0; i < n; ++i) {
    const dds_builtintopic_participant_t* p = samples[i];
    if (!si[i].valid_data || n_participants >= 256) continue;
    struct participant* q = &participants[n_participants++];
    memcpy(q->guid, p->key.v, 16);
    void* ud = NULL;
    size_t sz = 0;
    if (dds_qget_userdata(p->qos, &ud, &sz) && ud && sz > 0) {
      snprintf(q->user_data, sizeof q->user_data, "%.*s", (int)sz, (const char*)ud);
    } else {
      strcpy(q->user_data, "-");
    }
    dds_free(ud);
  }
  if (n > 0) dds_return_loan(reader, samples, n);
}

static void take_infos(dds_entity_t reader) {
  void* samples[BATCH] = {NULL};
  dds_sample_info_t si[BATCH];
  const dds_return_t n = dds_take(reader, samples, si, BATCH, BATCH);
  for (dds_return_t i = 0; i < n; ++i) {
    const rmw_dds_common_msg_dds__ParticipantEntitiesInfo_* m = samples[i];
    if (!si[i].valid_data) continue;
    struct info* rec = NULL;
    for (size_t k = 0; k < n_infos; ++k)
      if (memcmp(infos[k].gid, m->gid.data, GID_SIZE) == 0) rec = &infos[k];
    if (!rec) {
      if (n_infos >= 256) continue;
      rec = &infos[n_infos++];
      memset(rec, 0, sizeof *rec);
      memcpy(rec->gid, m->gid.data, GID_SIZE);
    }
    free(rec->text);
    free(rec->gids);
    rec->text = NULL;
    size_t len = 0, cap = 0;
    char line[1024], h[2 * GID_SIZE + 1];
    hex(h, m->gid.data, GID_SIZE);
    snprintf(line, sizeof line, "info %s\n", h);
    append(&rec->text, &len, &cap, line);
    rec->nodes = m->node_entities_info_seq._length;
    rec->n_gids = 0;
    for (uint32_t a = 0; a < m->node_entities_info_seq._length; ++a) {
      const rmw_dds_common_msg_dds__NodeEntitiesInfo_* node = &m->node_entities_info_seq._buffer[a];
      rec->n_gids += node->reader_gid_seq._length + node->writer_gid_seq._length;
    }
    rec->gids = malloc((rec->n_gids ? rec->n_gids : 1) * GID_SIZE);
    size_t g = 0;
    for (uint32_t a = 0; a < m->node_entities_info_seq._length; ++a) {
      const rmw_dds_common_msg_dds__NodeEntitiesInfo_* node = &m->node_entities_info_seq._buffer[a];
      snprintf(line, sizeof line, "node %s %s\n", node->node_namespace, node->node_name);
      append(&rec->text, &len, &cap, line);
      for (uint32_t r = 0; r < node->reader_gid_seq._length; ++r, ++g) {
        memcpy(rec->gids[g], node->reader_gid_seq._buffer[r].data, GID_SIZE);
        hex(h, node->reader_gid_seq._buffer[r].data, GID_SIZE);
        snprintf(line, sizeof line, "reader %s\n", h);
        append(&rec->text, &len, &cap, line);
      }
      for (uint32_t w = 0; w < node->writer_gid_seq._length; ++w, ++g) {
        memcpy(rec->gids[g], node->writer_gid_seq._buffer[w].data, GID_SIZE);
        hex(h, node->writer_gid_seq._buffer[w].data, GID_SIZE);
        snprintf(line, sizeof line, "writer %s\n", h);
        append(&rec->text, &len, &cap, line);
      }
    }
  }
  if (n > 0) dds_return_loan(reader, samples, n);
}

static void take_tf(dds_entity_t reader, const char* topic) {
  void* samples[BATCH] = {NULL};
  dds_sample_info_t si[BATCH];
  const dds_return_t n = dds_take(reader, samples, si, BATCH, BATCH);
  const dds_time_t now = dds_time();
  for (dds_return_t i = 0; i < n; ++i) {
    const tf2_msgs_msg_dds__TFMessage_* m = samples[i];
    if (!si[i].valid_data) continue;
    for (uint32_t k = 0; k < m->transforms._length; ++k) {
      const geometry_msgs_msg_dds__TransformStamped_* t = &m->transforms._buffer[k];
      char line[1024];
      snprintf(line, sizeof line, "tf %s %s %s %d %u %.17g %.17g %.17g %.17g %.17g %.17g %.17g %lld\n", topic,
               t->header.frame_id, t->child_frame_id, (int)t->header.stamp.sec, (unsigned)t->header.stamp.nanosec,
               t->transform.translation.x, t->transform.translation.y, t->transform.translation.z,
               t->transform.rotation.x, t->transform.rotation.y, t->transform.rotation.z, t->transform.rotation.w,
               (long long)now);
      append(&tf_text, &tf_len, &tf_cap, line);
      int known = 0;
      for (size_t c = 0; c < n_tf_children; ++c) known = known || strcmp(tf_children[c], t->child_frame_id) == 0;
      if (!known && n_tf_children < 256) snprintf(tf_children[n_tf_children++], 128, "%s", t->child_frame_id);
    }
  }
  if (n > 0) dds_return_loan(reader, samples, n);
}

/* Whether a GID (a GUID zero-padded) is an endpoint the built-in topics announced. */
static int announced(const unsigned char* gid) {
  for (size_t i = 0; i < n_endpoints; ++i)
    if (memcmp(endpoints[i].guid, gid, 16) == 0) return 1;
  return 0;
}

static int complete(long min_nodes, long min_children) {
  size_t nodes = 0;
  for (size_t k = 0; k < n_infos; ++k) {
    nodes += infos[k].nodes;
    for (size_t g = 0; g < infos[k].n_gids; ++g)
      if (!announced(infos[k].gids[g])) return 0;
  }
  return (long)nodes >= min_nodes && (long)n_tf_children >= min_children;
}

static dds_entity_t reader_on(dds_entity_t participant, const dds_topic_descriptor_t* desc, const char* name,
                              int transient_local, int depth) {
  const dds_entity_t topic = dds_create_topic(participant, desc, name, NULL, NULL);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, depth > 0 ? DDS_HISTORY_KEEP_LAST : DDS_HISTORY_KEEP_ALL, depth > 0 ? depth : 1);
  const dds_entity_t r = dds_create_reader(participant, topic, q, NULL);
  dds_delete_qos(q);
  return r;
}

int main(int argc, char** argv) {
  if (argc != 5) {
    fprintf(stderr, "usage: ros_graph_peer DOMAIN TIMEOUT_S MIN_NODES MIN_TF_CHILDREN\n");
    return 2;
  }
  const dds_entity_t participant = dds_create_participant((dds_domainid_t)atoi(argv[1]), NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "ros_graph_peer: no participant: %s\n", dds_strretcode(participant));
    return 1;
  }
  const dds_time_t deadline = dds_time() + (dds_time_t)(atof(argv[2]) * 1e9);
  const long min_nodes = atol(argv[3]), min_children = atol(argv[4]);
  const dds_entity_t pubs = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, NULL, NULL);
  const dds_entity_t subs = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, NULL, NULL);
  const dds_entity_t parts = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, NULL, NULL);
  /* Keep-all: ros_discovery_info is keyless, so one history holds every participant's samples. */
  const dds_entity_t graph =
      reader_on(participant, &rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc, "ros_discovery_info", 1, 0);
  const dds_entity_t tf = reader_on(participant, &tf2_msgs_msg_dds__TFMessage__desc, "rt/tf", 0, 100);
  const dds_entity_t tf_static = reader_on(participant, &tf2_msgs_msg_dds__TFMessage__desc, "rt/tf_static", 1, 0);
  if (pubs < 0 || subs < 0 || parts < 0 || graph < 0 || tf < 0 || tf_static < 0) {
    fprintf(stderr, "ros_graph_peer: cannot create its readers\n");
    return 1;
  }
  /* Woken by data on the graph and TF readers (so a transform is taken within its delivery,
   * not a polling period, after it was sent), else every 20 ms for the built-in topics. */
  const dds_entity_t ws = dds_create_waitset(participant);
  dds_waitset_attach(ws, dds_create_readcondition(graph, DDS_ANY_STATE), 0);
  dds_waitset_attach(ws, dds_create_readcondition(tf, DDS_ANY_STATE), 0);
  dds_waitset_attach(ws, dds_create_readcondition(tf_static, DDS_ANY_STATE), 0);
  int status = 3;
  while (dds_time() < deadline) {
    take_participants(parts);
    take_endpoints(pubs, 1);
    take_endpoints(subs, 0);
    take_infos(graph);
    take_tf(tf, "rt/tf");
    take_tf(tf_static, "rt/tf_static");
    if (complete(min_nodes, min_children)) {
      status = 0;
      break;
    }
    dds_waitset_wait(ws, NULL, 0, DDS_MSECS(20));
  }
  char h[2 * GID_SIZE + 1];
  for (size_t i = 0; i < n_participants; ++i) {
    hex(h, participants[i].guid, 16);
    printf("participant %s %s\n", h, participants[i].user_data);
  }
  for (size_t i = 0; i < n_endpoints; ++i) {
    hex(h, endpoints[i].guid, 16);
    printf("%s %s %s %s\n", endpoints[i].is_pub ? "pub" : "sub", h, endpoints[i].topic, endpoints[i].type);
  }
  for (size_t k = 0; k < n_infos; ++k) fputs(infos[k].text, stdout);
  if (tf_text) fputs(tf_text, stdout);
  if (status != 0) fprintf(stderr, "ros_graph_peer: timed out\n");
  fflush(stdout);
  dds_delete(participant);
  return status;
}
