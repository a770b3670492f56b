#!/usr/bin/env python3
"""The Python client (clients/python/cmaps_client) against a real cmaps-server.

Starts build/bin/cmaps-server on 127.0.0.1 (port 0) over a temporary data folder, builds
a 4-shape collection by upload (ground-truth initial maps, 64 samples: seconds), and
checks the answers against the library's own: GetMap equals `cmaps export` on the
snapshot the server wrote, lookups equal the map, a transfer equals a gather through the
dense map; then the codes of bad requests, and tokens on a second server. Every wait is
bounded and the servers are always killed. Exits 77 (ctest: skipped) when Debian's
python3-grpcio / python3-protobuf or the generated stubs are missing.

Run by ctest (tests/python/CMakeLists.txt sets the paths), or by hand from the
repository: /usr/bin/python3 tests/python/test_client.py -v
"""

import atexit
import csv
import math
import os
import random
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest
from collections import defaultdict

SKIPPED = 77
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.path.join(REPO, "build")
sys.path.insert(0, os.path.join(REPO, "clients", "python"))
try:
    import grpc
    from cmaps_client import AttributeChannel, Client, CmapsError, InconsistentResponseError
    from cmaps_client.client import assemble_maps
    from cmaps.v1 import maps_pb2
except ImportError as error:
    print(f"test_client.py: skipped: {error}")
    sys.exit(SKIPPED)

SERVER = os.environ.get("CMAPS_SERVER_BINARY", os.path.join(BUILD, "bin", "cmaps-server"))
CLI = os.environ.get("CMAPS_CLI_BINARY", os.path.join(BUILD, "bin", "cmaps"))
MAKE_COLLECTION = os.environ.get("CMAPS_TEST_COLLECTION_BINARY",
                                 os.path.join(BUILD, "tests", "python_test_collection"))
NUM_SHAPES = 4
SAMPLES = 64
COLLECTION = "pyclient"
STARTUP_SECONDS = 30.0
RPC_SECONDS = 60.0
BUILD_SECONDS = 180.0


def log(message):
    print(f"[test_client] {message}", file=sys.stderr, flush=True)


class ServerProcess:
    """build/bin/cmaps-server on 127.0.0.1:0; its port read from its stdout ("port N")."""

    def __init__(self, data_dir, log_path, *extra_args):
        self.log_path = log_path
        self._log = open(log_path, "wb")
        command = [SERVER, "--listen", "127.0.0.1:0", "--data-dir", data_dir, *extra_args]
        # SIGKILL to the server when this process dies, whatever kills it (util-linux's
        # setpriv sets the parent-death signal, then execs the server in its place).
        if shutil.which("setpriv"):
            command = ["setpriv", "--pdeathsig", "KILL", *command]
        self.process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=self._log,
                                        stdin=subprocess.DEVNULL)
        atexit.register(self.stop)
        self.port = self._read_port()
        self.address = f"127.0.0.1:{self.port}"

    def _read_port(self):
        end = time.monotonic() + STARTUP_SECONDS
        text = b""
        while b"\n" not in text:
            left = end - time.monotonic()
            if left <= 0 or self.process.poll() is not None:
                self.stop()
                raise RuntimeError(f"cmaps-server printed no port in {STARTUP_SECONDS} s "
                                   f"(exit {self.process.returncode}): {self.log_tail()}")
            ready, _, _ = select.select([self.process.stdout], [], [], min(left, 0.5))
            if ready:
                chunk = os.read(self.process.stdout.fileno(), 4096)
                if not chunk:
                    continue  # closed: poll() tells on the next turn
                text += chunk
        line = text.split(b"\n", 1)[0].decode()
        if not line.startswith("port "):
            self.stop()
            raise RuntimeError(f"cmaps-server printed {line!r}, not 'port N'")
        return int(line.split()[1])

    def log_tail(self):
        self._log.flush()
        with open(self.log_path, "rb") as stream:
            return stream.read()[-2000:].decode(errors="replace")

    def stop(self):
        """SIGTERM, then SIGKILL after 10 s; always reaped. Idempotent."""
        if self._log.closed:
            return
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(timeout=10)
        self.process.stdout.close()
        self._log.close()


def temporary_folder(prefix):
    """A folder removed at the end of the process (and by the class's cleanups)."""
    folder = tempfile.mkdtemp(prefix=prefix)
    atexit.register(shutil.rmtree, folder, ignore_errors=True)
    return folder


def run(command, timeout=120):
    result = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    if result.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} exited {result.returncode}:\n"
                           f"{result.stdout}{result.stderr}")
    return result


def read_export(path):
    """`cmaps export` CSV: {(source, target): set of (source vertex, target vertex)}."""
    rows = defaultdict(set)
    with open(path, newline="") as stream:
        reader = csv.reader(stream)
        assert next(reader) == ["source_shape", "target_shape", "source_vertex",
                                "target_vertex"]
        for source, target, source_vertex, target_vertex in reader:
            rows[(source, target)].add((int(source_vertex), int(target_vertex)))
    return rows


def make_collection(folder):
    run([MAKE_COLLECTION, folder, str(NUM_SHAPES)], timeout=120)
    shapes = os.path.join(folder, "shapes")
    meshes = sorted(os.path.join(shapes, name) for name in os.listdir(shapes)
                    if name.endswith(".off"))
    return meshes, os.path.join(folder, "initial_maps.csv")


class ClientTest(unittest.TestCase):
    """One server, one collection built by upload, shared by every test."""

    @classmethod
    def setUpClass(cls):
        started = time.monotonic()
        cls.root = temporary_folder("cmaps_python_test_")
        cls.addClassCleanup(shutil.rmtree, cls.root, ignore_errors=True)
        cls.meshes, cls.initial_maps = make_collection(os.path.join(cls.root, "input"))
        cls.shape_names = [os.path.splitext(os.path.basename(m))[0] for m in cls.meshes]
        generated = time.monotonic()

        cls.data_dir = os.path.join(cls.root, "data")
        cls.server = ServerProcess(cls.data_dir, os.path.join(cls.root, "server.log"))
        cls.addClassCleanup(cls.server.stop)
        cls.client = Client(cls.server.address, timeout=RPC_SECONDS)
        cls.addClassCleanup(cls.client.close)
        cls.client.wait_serving(timeout=STARTUP_SECONDS)
        serving = time.monotonic()

        cls.events = []
        # Small chunks, so that every file goes up in several of them.
        cls.build = cls.client.build(COLLECTION, cls.meshes, cls.initial_maps,
                                     samples=SAMPLES, chunk_bytes=16384,
                                     progress=cls.events.append, timeout=BUILD_SECONDS)
        built = time.monotonic()
        cls.snapshot = os.path.join(cls.data_dir, "collections", COLLECTION,
                                    "v00000001.cmaps")
        cls.export_csv = os.path.join(cls.root, "export.csv")
        run([CLI, "export", "--network", cls.snapshot, "--level", "samples", "--out",
             cls.export_csv])
        cls.exported = read_export(cls.export_csv)
        log(f"collection generated in {generated - started:.2f} s, server SERVING in "
            f"{serving - generated:.2f} s, build by upload in {built - serving:.2f} s "
            f"({len(cls.events)} events), CLI export in {time.monotonic() - built:.2f} s")

    def test_health_is_serving_overall_and_per_service(self):
        self.assertEqual(self.client.health(), "SERVING")
        for service in ("cmaps.v1.Collections", "cmaps.v1.Maps", "cmaps.v1.Transfer"):
            self.assertEqual(self.client.health(service), "SERVING", service)

    def test_build_by_upload_reports_progress_and_writes_version_1(self):
        self.assertEqual(self.build.version, 1)
        self.assertGreaterEqual(len(self.events), 2)
        self.assertEqual(self.events[-1].state, 3)  # JOB_STATE_SUCCEEDED
        self.assertTrue(all(e.job_id == self.build.job_id for e in self.events))
        self.assertTrue(any(e.stage for e in self.events))
        self.assertEqual(self.build.summary["shapes"], NUM_SHAPES)
        self.assertTrue(os.path.isfile(self.snapshot))
        info = self.client.get_collection(COLLECTION)
        self.assertEqual((info.version, info.current_version, list(info.versions)), (1, 1, [1]))
        self.assertEqual([s.name for s in info.shapes], self.shape_names)
        self.assertTrue(all(s.num_samples == SAMPLES for s in info.shapes))
        listed = {c.name: c.current_version for c in self.client.list_collections()}
        self.assertEqual(listed, {COLLECTION: 1})

    def test_get_map_equals_cli_export(self):
        pairs = [(s, t) for s in self.shape_names for t in self.shape_names if s != t]
        self.assertEqual(set(self.exported), set(pairs))
        started = time.monotonic()
        for source, target in pairs:
            got = self.client.get_map(COLLECTION, source, target, "samples")
            self.assertEqual(got.version, 1)
            self.assertEqual(len(got.rows()), len(set(got.rows())))
            self.assertEqual(set(got.rows()), self.exported[(source, target)],
                             f"{source} -> {target}")
        log(f"{len(pairs)} GetMap (samples) in {time.monotonic() - started:.3f} s")
        every = self.client.get_maps(COLLECTION, level="samples")
        self.assertEqual({pair: set(m.rows()) for pair, m in every.items()},
                         dict(self.exported))

    def test_pinned_version_answers(self):
        got = self.client.get_map(COLLECTION, self.shape_names[0], self.shape_names[1],
                                  version=1)
        self.assertEqual(got.version, 1)

    def test_lookups_equal_the_map(self):
        source, target = self.shape_names[0], self.shape_names[2]
        image_of = dict(self.exported[(source, target)])
        vertices = sorted(image_of)
        answer = self.client.lookup(COLLECTION, source, target, vertices, with_route=True)
        self.assertEqual(answer.version, 1)
        self.assertEqual([p.source_vertex for p in answer.images], vertices)
        self.assertEqual([p.target_vertex for p in answer.images],
                         [image_of[v] for v in vertices])
        for point in answer.images:
            self.assertEqual((point.route[0], point.route[-1]), (source, target))
            self.assertTrue(math.isfinite(point.distance))
        # Any vertex goes through its nearest sample: the map's image of that sample.
        sample_vertex = {p.source_sample: p.source_vertex for p in answer.images}
        num_vertices = {s.name: s.num_vertices
                        for s in self.client.get_collection(COLLECTION).shapes}
        rng = random.Random(9)
        others = [rng.randrange(num_vertices[source]) for _ in range(200)]
        for point in self.client.lookup(COLLECTION, source, target, others).images:
            self.assertEqual(point.target_vertex,
                             image_of[sample_vertex[point.source_sample]], point)

    def test_stream_lookup_answers_each_request_with_its_own_status(self):
        source, target = self.shape_names[1], self.shape_names[3]
        image_of = dict(self.exported[(source, target)])
        vertices = sorted(image_of)[:10]
        answers = list(self.client.stream_lookup(COLLECTION, [
            (source, target, vertices),
            (source, target, [10**7]),     # out of range: this answer only
            (source, "no_such_shape", [0]),
            (target, source, [0, 1]),
        ]))
        self.assertEqual([a.request_id for a in answers], [0, 1, 2, 3])
        self.assertIsNone(answers[0].error)
        self.assertEqual([p.target_vertex for p in answers[0].response.images],
                         [image_of[v] for v in vertices])
        self.assertEqual(answers[1].error.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertEqual(answers[2].error.code, grpc.StatusCode.NOT_FOUND)
        self.assertIsNone(answers[3].error)
        self.assertEqual(len(answers[3].response.images), 2)
        self.assertTrue(all(a.version == 1 for a in answers))

    def test_cycle_stats(self):
        stats = self.client.cycle_stats(COLLECTION)
        self.assertEqual(stats.version, 1)
        self.assertEqual(sorted(s.shape for s in stats.shapes), self.shape_names)
        self.assertGreater(stats.num_two_cycles, 0)
        self.assertTrue(math.isfinite(stats.cycle.mean) and stats.cycle.mean >= 0)
        cycles = self.client.cycle_errors(COLLECTION, self.shape_names[0])
        self.assertTrue(cycles)
        self.assertTrue(all(c.shapes[0] == self.shape_names[0] for c in cycles))

    def test_transfer_equals_a_gather_through_the_dense_map(self):
        source, target = self.shape_names[0], self.shape_names[1]
        num_vertices = {s.name: s.num_vertices
                        for s in self.client.get_collection(COLLECTION).shapes}
        n = num_vertices[source]
        rng = random.Random(2012)
        scalar = [rng.uniform(-1, 1) for _ in range(n)]
        labels = [rng.randrange(-5, 1 << 40) for _ in range(n)]
        colors = [(rng.random(), rng.random(), rng.random()) for _ in range(n)]
        started = time.monotonic()
        dense = self.client.get_map(COLLECTION, target, source, "vertices")  # phi_ji
        mapped = time.monotonic()
        result = self.client.transfer(COLLECTION, source, target, [
            AttributeChannel("height", "scalar", scalar),
            AttributeChannel("part", "label", labels),
            AttributeChannel("rgb", "color", colors),
        ])
        log(f"dense GetMap {target} -> {source} ({len(dense.target_vertices)} rows) in "
            f"{mapped - started:.3f} s, transfer in {time.monotonic() - mapped:.3f} s")
        self.assertEqual(dense.source_vertices, list(range(num_vertices[target])))
        self.assertEqual((result.version, result.target_vertices),
                         (1, num_vertices[target]))
        self.assertEqual(result.values["height"], [scalar[u] for u in dense.target_vertices])
        self.assertEqual(result.values["part"], [labels[u] for u in dense.target_vertices])
        self.assertEqual(result.per_vertex("rgb"), [colors[u] for u in dense.target_vertices])

    def test_dense_map_equals_cli_export(self):
        source, target = self.shape_names[3], self.shape_names[2]
        pairs = os.path.join(self.root, "dense_pairs.txt")
        with open(pairs, "w") as stream:
            stream.write(f"{source},{target}\n")
        out = os.path.join(self.root, "dense.csv")
        run([CLI, "export", "--network", self.snapshot, "--level", "vertices", "--pairs",
             pairs, "--out", out])
        got = self.client.get_map(COLLECTION, source, target, "vertices")
        self.assertEqual(set(got.rows()), read_export(out)[(source, target)])

    def test_bad_requests_get_their_codes(self):
        a, b = self.shape_names[0], self.shape_names[1]
        cases = [
            ("unknown collection", grpc.StatusCode.NOT_FOUND,
             lambda: self.client.get_map("no-such-collection", a, b)),
            ("bad collection name", grpc.StatusCode.INVALID_ARGUMENT,
             lambda: self.client.get_map("Bad Name!", a, b)),
            ("unknown shape", grpc.StatusCode.NOT_FOUND,
             lambda: self.client.get_map(COLLECTION, a, "no_such_shape")),
            ("level unspecified", grpc.StatusCode.INVALID_ARGUMENT,
             lambda: self.client.get_map(COLLECTION, a, b, level=0)),
            ("vertex out of range", grpc.StatusCode.INVALID_ARGUMENT,
             lambda: self.client.lookup(COLLECTION, a, b, [0, 10**7])),
            ("pinned version 99", grpc.StatusCode.FAILED_PRECONDITION,
             lambda: self.client.get_map(COLLECTION, a, b, version=99)),
            ("pinned version 99, lookup", grpc.StatusCode.FAILED_PRECONDITION,
             lambda: self.client.lookup(COLLECTION, a, b, [0], version=99)),
            ("unknown collection, stats", grpc.StatusCode.NOT_FOUND,
             lambda: self.client.cycle_stats("no-such-collection")),
            ("transfer values missing", grpc.StatusCode.INVALID_ARGUMENT,
             lambda: self.client.transfer(COLLECTION, a, b,
                                          [AttributeChannel("x", "scalar", [1.0, 2.0])])),
            ("unknown job", grpc.StatusCode.NOT_FOUND,
             lambda: list(self.client.watch_build("0123456789abcdef"))),
        ]
        for what, code, call in cases:
            with self.subTest(what):
                with self.assertRaises(CmapsError) as raised:
                    call()
                self.assertEqual(raised.exception.code, code, str(raised.exception))
                self.assertTrue(raised.exception.details)
        self.assertEqual(self.client.health(), "SERVING")  # and it goes on serving


class TokenTest(unittest.TestCase):
    """A server with --token-file: BuildCollection without the token, or with a wrong
    one, is refused; health and reads need none (no --read-token-file)."""

    @classmethod
    def setUpClass(cls):
        cls.root = temporary_folder("cmaps_python_token_test_")
        cls.addClassCleanup(shutil.rmtree, cls.root, ignore_errors=True)
        cls.token = "s3cret-token-for-tests"
        token_file = os.path.join(cls.root, "token")
        with open(token_file, "w") as stream:
            stream.write(cls.token + "\n")
        cls.meshes, cls.initial_maps = make_collection(os.path.join(cls.root, "input"))
        cls.server = ServerProcess(os.path.join(cls.root, "data"),
                                   os.path.join(cls.root, "server.log"),
                                   "--token-file", token_file)
        cls.addClassCleanup(cls.server.stop)

    def client(self, token):
        client = Client(self.server.address, token=token, timeout=RPC_SECONDS)
        self.addCleanup(client.close)
        return client

    def test_build_needs_the_right_token(self):
        anonymous = self.client(None)
        anonymous.wait_serving(timeout=STARTUP_SECONDS)  # health needs no token
        self.assertEqual(anonymous.list_collections(), [])  # nor do reads here
        for token, code in ((None, grpc.StatusCode.UNAUTHENTICATED),
                            ("wrong-token", grpc.StatusCode.PERMISSION_DENIED)):
            with self.subTest(token=token):
                with self.assertRaises(CmapsError) as raised:
                    self.client(token).start_build("guarded", self.meshes, self.initial_maps,
                                                   samples=SAMPLES)
                self.assertEqual(raised.exception.code, code, str(raised.exception))
                self.assertEqual(raised.exception.rpc, "Collections.BuildCollection")
        owner = self.client(self.token)
        built = owner.build("guarded", self.meshes, self.initial_maps, samples=SAMPLES,
                            timeout=BUILD_SECONDS)
        self.assertEqual(built.version, 1)
        self.assertEqual(anonymous.get_collection("guarded").current_version, 1)

        # The other mutating RPCs need the token too.
        for call in (lambda c: c.delete_collection("guarded"),
                     lambda c: c.cancel_build(built.job_id)):
            with self.assertRaises(CmapsError) as raised:
                call(anonymous)
            self.assertEqual(raised.exception.code, grpc.StatusCode.UNAUTHENTICATED)
        with self.assertRaises(CmapsError) as raised:
            owner.cancel_build(built.job_id)  # it has ended
        self.assertEqual(raised.exception.code, grpc.StatusCode.FAILED_PRECONDITION)
        self.assertEqual(owner.delete_collection("guarded"), [1])
        with self.assertRaises(CmapsError) as raised:
            anonymous.get_collection("guarded")
        self.assertEqual(raised.exception.code, grpc.StatusCode.NOT_FOUND)


def make_self_signed_certificate(folder):
    """A key and a self-signed certificate for 127.0.0.1 (openssl CLI), or None."""
    key, cert = os.path.join(folder, "key.pem"), os.path.join(folder, "cert.pem")
    try:
        subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes",
                        "-days", "1", "-subj", "/CN=localhost",
                        "-addext", "subjectAltName=IP:127.0.0.1,DNS:localhost",
                        "-keyout", key, "-out", cert],
                       check=True, capture_output=True, timeout=60)
    except (OSError, subprocess.SubprocessError):
        return None
    return key, cert


class TlsTest(unittest.TestCase):
    """A server with --tls-cert/--tls-key: a client trusting its certificate is served;
    a plaintext client is refused with UNAVAILABLE, and the server keeps serving."""

    @classmethod
    def setUpClass(cls):
        cls.root = temporary_folder("cmaps_python_tls_test_")
        cls.addClassCleanup(shutil.rmtree, cls.root, ignore_errors=True)
        pair = make_self_signed_certificate(cls.root)
        if pair is None:
            raise unittest.SkipTest("the openssl command is not available")
        key, cert = pair
        with open(cert, "rb") as stream:
            cls.certificate = stream.read()
        cls.server = ServerProcess(os.path.join(cls.root, "data"),
                                   os.path.join(cls.root, "server.log"),
                                   "--tls-cert", cert, "--tls-key", key)
        cls.addClassCleanup(cls.server.stop)

    def test_tls_client_is_served_and_plaintext_is_refused(self):
        secure = Client(self.server.address, root_certificates=self.certificate,
                        timeout=RPC_SECONDS)
        self.addCleanup(secure.close)
        secure.wait_serving(timeout=STARTUP_SECONDS)
        self.assertEqual(secure.list_collections(), [])
        plain = Client(self.server.address, timeout=RPC_SECONDS)
        self.addCleanup(plain.close)
        with self.assertRaises(CmapsError) as raised:
            plain.list_collections()
        self.assertEqual(raised.exception.code, grpc.StatusCode.UNAVAILABLE)
        self.assertEqual(secure.list_collections(), [])


class AssembleMapsTest(unittest.TestCase):
    """The client's reassembly of MapChunk streams, on made-up chunks (no server)."""

    @staticmethod
    def chunk(first_row, targets, version=1, total=5, last=False, source="a"):
        return maps_pb2.MapChunk(version=version, source=source, target="b", level=1,
                                 first_row=first_row, total_rows=total,
                                 source_vertices=[10 + t for t in targets],
                                 target_vertices=targets, last=last)

    def test_chunks_in_order_make_one_map(self):
        maps = list(assemble_maps("GetMap", [self.chunk(0, [0, 1, 2]),
                                             self.chunk(3, [3, 4], last=True)]))
        self.assertEqual(len(maps), 1)
        self.assertEqual(maps[0].rows(), [(10 + t, t) for t in range(5)])

    def test_broken_streams_are_refused(self):
        cases = {
            "two versions": [self.chunk(0, [0, 1, 2]),
                             self.chunk(3, [3, 4], version=2, last=True)],
            "a gap": [self.chunk(0, [0, 1]), self.chunk(3, [3, 4], last=True)],
            "rows missing at the end": [self.chunk(0, [0, 1, 2], last=True)],
            "no last chunk": [self.chunk(0, [0, 1, 2])],
            "a pair cut short": [self.chunk(0, [0, 1, 2]),
                                 self.chunk(0, [0], total=1, last=True, source="c")],
        }
        for what, chunks in cases.items():
            with self.subTest(what):
                with self.assertRaises(InconsistentResponseError) as raised:
                    list(assemble_maps("GetMap", chunks))
                self.assertEqual(raised.exception.code, grpc.StatusCode.DATA_LOSS)


def interrupted(number, frame):
    # SIGTERM (ctest's timeout, a user): unwind like Ctrl-C, so that the servers are
    # stopped and the folders removed (atexit) rather than left behind.
    raise KeyboardInterrupt(f"signal {number}")


if __name__ == "__main__":
    signal.signal(signal.SIGTERM, interrupted)
    for path in (SERVER, CLI, MAKE_COLLECTION):
        if not os.access(path, os.X_OK):
            print(f"test_client.py: {path} is not built")
            sys.exit(1)
    unittest.main()
