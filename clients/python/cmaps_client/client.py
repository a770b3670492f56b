"""Client: the cmaps.v1 services (Collections, Maps, Transfer) and grpc.health.v1.

Every method takes the collection by name and an optional pinned `version` (0: the
current one). Failed RPCs raise CmapsError carrying the grpc.StatusCode; answers that
break the contract (chunks of different versions, rows out of order, a stream that ends
early) raise InconsistentResponseError.
"""

import dataclasses
import json
import os
import time
from typing import Callable, Dict, Iterable, Iterator, List, Optional, Sequence, Tuple

import grpc

from cmaps_client._stubs import (collections_pb2, collections_pb2_grpc, common_pb2,
                                 health_pb2, health_pb2_grpc, maps_pb2, maps_pb2_grpc,
                                 transfer_pb2, transfer_pb2_grpc)

MAX_CHUNK_BYTES = 1 << 20  # the contract's limit on an upload chunk
# Values per AttributeChunk sent: 8 bytes each (a label takes at most 10), < 1 MiB.
_TRANSFER_CHUNK_VALUES = 65536

_LEVELS = {
    "samples": common_pb2.MAP_LEVEL_SAMPLES,
    "vertices": common_pb2.MAP_LEVEL_VERTICES,
}
_METRICS = {
    None: collections_pb2.METRIC_UNSPECIFIED,
    "geodesic": collections_pb2.METRIC_GEODESIC,
    "euclidean": collections_pb2.METRIC_EUCLIDEAN,
}
_ATTRIBUTE_KINDS = {
    "scalar": (transfer_pb2.ATTRIBUTE_KIND_SCALAR, 1),
    "vector": (transfer_pb2.ATTRIBUTE_KIND_VECTOR, 0),
    "color": (transfer_pb2.ATTRIBUTE_KIND_COLOR, 3),
    "uv": (transfer_pb2.ATTRIBUTE_KIND_UV, 2),
    "label": (transfer_pb2.ATTRIBUTE_KIND_LABEL, 1),
}
_FINAL_JOB_STATES = (collections_pb2.JOB_STATE_SUCCEEDED, collections_pb2.JOB_STATE_FAILED,
                     collections_pb2.JOB_STATE_CANCELLED)
_CODES_BY_NUMBER = {code.value[0]: code for code in grpc.StatusCode}


class CmapsError(Exception):
    """A failed RPC: `code` is its grpc.StatusCode, `details` the server's message."""

    def __init__(self, rpc: str, code: grpc.StatusCode, details: str):
        super().__init__(f"{rpc}: {code.name}: {details}")
        self.rpc = rpc
        self.code = code
        self.details = details


class InconsistentResponseError(CmapsError):
    """The server's answer breaks the contract (code DATA_LOSS)."""

    def __init__(self, rpc: str, details: str):
        super().__init__(rpc, grpc.StatusCode.DATA_LOSS, details)


def _status_code(number: int) -> grpc.StatusCode:
    return _CODES_BY_NUMBER.get(number, grpc.StatusCode.UNKNOWN)


def _wrap(rpc: str, error: grpc.RpcError) -> CmapsError:
    return CmapsError(rpc, error.code(), error.details() or "")


def _level(level) -> int:
    if isinstance(level, str):
        if level not in _LEVELS:
            raise ValueError(f"level must be one of {sorted(_LEVELS)}, got {level!r}")
        return _LEVELS[level]
    return int(level)  # a common_pb2.MapLevel value, passed through (tests send bad ones)


@dataclasses.dataclass
class Map:
    """phi_ij reassembled from its chunks. At level vertices, row r is source vertex r."""
    version: int
    source: str
    target: str
    level: int
    source_vertices: List[int]
    target_vertices: List[int]

    def rows(self) -> List[Tuple[int, int]]:
        """(source vertex, target vertex) per row, as `cmaps export` writes them."""
        return list(zip(self.source_vertices, self.target_vertices))


def assemble_maps(rpc: str, chunks: Iterable) -> Iterator[Map]:
    """Maps from a stream of MapChunk, one pair after the other, checking that every
    chunk has the same version and that rows arrive in order and complete."""
    current, version = None, None
    for chunk in chunks:
        if version is None:
            version = chunk.version
        elif chunk.version != version:
            raise InconsistentResponseError(
                rpc, f"a chunk of version {chunk.version} in a stream of version {version}")
        if current is None:
            current = Map(version=chunk.version, source=chunk.source, target=chunk.target,
                          level=chunk.level, source_vertices=[], target_vertices=[])
            total = chunk.total_rows
        elif (chunk.source, chunk.target) != (current.source, current.target):
            raise InconsistentResponseError(
                rpc, f"{current.source}->{current.target} ended without its last chunk")
        if chunk.first_row != len(current.target_vertices) or chunk.total_rows != total:
            raise InconsistentResponseError(
                rpc, f"{current.source}->{current.target}: chunk at row {chunk.first_row} "
                f"of {chunk.total_rows}, expected row {len(current.target_vertices)} "
                f"of {total}")
        current.target_vertices.extend(chunk.target_vertices)
        if chunk.level == common_pb2.MAP_LEVEL_SAMPLES:
            if len(chunk.source_vertices) != len(chunk.target_vertices):
                raise InconsistentResponseError(
                    rpc, f"{current.source}->{current.target}: "
                    f"{len(chunk.source_vertices)} source and "
                    f"{len(chunk.target_vertices)} target vertices in one chunk")
            current.source_vertices.extend(chunk.source_vertices)
        if chunk.last:
            if len(current.target_vertices) != total:
                raise InconsistentResponseError(
                    rpc, f"{current.source}->{current.target}: "
                    f"{len(current.target_vertices)} rows of {total}")
            if current.level != common_pb2.MAP_LEVEL_SAMPLES:
                current.source_vertices = list(range(total))
            yield current
            current = None
    if current is not None:
        raise InconsistentResponseError(
            rpc, f"{current.source}->{current.target}: the stream ended before the last chunk")


@dataclasses.dataclass
class BuildResult:
    job_id: str
    collection: str
    version: int           # the version the build made
    summary: dict          # the document `cmaps build --summary` writes
    events: int            # WatchBuild events seen
    elapsed_seconds: float # the job's running time, as the server reports it


@dataclasses.dataclass
class AttributeChannel:
    """One per-vertex attribute of the source shape.

    kind: scalar, vector, color, uv or label. values: one entry per source vertex (a
    number, or a sequence of `components` numbers), or already flat and interleaved
    (values[k * components + c]). Labels are integers.
    """
    name: str
    kind: str
    values: Sequence
    components: int = 0  # 0: the kind's default (vector: taken from the first value)


@dataclasses.dataclass
class TransferResult:
    version: int
    target_vertices: int
    components: Dict[str, int]
    values: Dict[str, list]  # per channel, flat and interleaved like the input

    def per_vertex(self, name: str) -> list:
        """The channel's values as one entry per target vertex (tuples if components > 1)."""
        flat, width = self.values[name], self.components[name]
        if width == 1:
            return list(flat)
        return [tuple(flat[k:k + width]) for k in range(0, len(flat), width)]


@dataclasses.dataclass
class StreamLookupAnswer:
    """One StreamLookup answer: `response` (a LookupPointsResponse) or `error`."""
    request_id: int
    version: int
    response: Optional[object]
    error: Optional[CmapsError]


class Client:
    """A connection to one cmaps-server.

    target: "host:port". token: the bearer token, sent as metadata
    `authorization: Bearer <token>` on every RPC. root_certificates: PEM bytes to serve
    TLS against (None: plaintext). timeout: the deadline in seconds of every RPC, streams
    included, unless a method is given its own (None: no deadline).
    """

    def __init__(self, target: str, token: Optional[str] = None, *,
                 root_certificates: Optional[bytes] = None,
                 timeout: Optional[float] = 60.0,
                 channel_options: Sequence[Tuple[str, object]] = ()):
        if root_certificates is not None:
            credentials = grpc.ssl_channel_credentials(root_certificates=root_certificates)
            self._channel = grpc.secure_channel(target, credentials, options=channel_options)
        else:
            self._channel = grpc.insecure_channel(target, options=channel_options)
        self._metadata = (("authorization", f"Bearer {token}"),) if token else ()
        self._timeout = timeout
        self._collections = collections_pb2_grpc.CollectionsStub(self._channel)
        self._maps = maps_pb2_grpc.MapsStub(self._channel)
        self._transfer = transfer_pb2_grpc.TransferStub(self._channel)
        self._health = health_pb2_grpc.HealthStub(self._channel)

    def close(self) -> None:
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        self.close()

    # ---- calls -------------------------------------------------------------------------

    def _deadline(self, timeout):
        return self._timeout if timeout is None else timeout

    def _unary(self, rpc: str, method, request, timeout=None):
        try:
            return method(request, timeout=self._deadline(timeout), metadata=self._metadata)
        except grpc.RpcError as error:
            raise _wrap(rpc, error) from None

    def _stream(self, rpc: str, method, request, timeout=None) -> Iterator:
        """The messages of a server (or bidirectional) stream; errors as CmapsError."""
        call = method(request, timeout=self._deadline(timeout), metadata=self._metadata)
        try:
            yield from call
        except grpc.RpcError as error:
            raise _wrap(rpc, error) from None
        finally:
            call.cancel()  # a no-op once the stream has ended; frees it if abandoned

    @staticmethod
    def _ref(collection: str, version: int):
        return common_pb2.CollectionRef(collection=collection, version=version)

    # ---- health ------------------------------------------------------------------------

    def health(self, service: str = "", timeout: Optional[float] = None) -> str:
        """grpc.health.v1 Check: "SERVING", "NOT_SERVING", ... ("" is the whole server)."""
        response = self._unary("Health.Check", self._health.Check,
                               health_pb2.HealthCheckRequest(service=service), timeout)
        return health_pb2.HealthCheckResponse.ServingStatus.Name(response.status)

    def wait_serving(self, timeout: float = 30.0, service: str = "") -> None:
        """Polls health until SERVING (the server loads its stored collections first)."""
        end = time.monotonic() + timeout
        last = "no answer"
        while True:
            left = end - time.monotonic()
            if left <= 0:
                raise CmapsError("Health.Check", grpc.StatusCode.DEADLINE_EXCEEDED,
                                 f"not SERVING after {timeout} s (last: {last})")
            try:
                last = self.health(service, timeout=min(left, 5.0))
                if last == "SERVING":
                    return
            except CmapsError as error:
                if error.code not in (grpc.StatusCode.UNAVAILABLE,
                                      grpc.StatusCode.DEADLINE_EXCEEDED):
                    raise
                last = str(error)
            time.sleep(min(0.1, max(0.0, end - time.monotonic())))

    # ---- collections -------------------------------------------------------------------

    def start_build(self, collection: str, meshes: Iterable, initial_maps=None, *,
                    samples: int = 0, metric: Optional[str] = None, max_bases: int = 0,
                    skip_invalid: bool = False, chunk_bytes: int = MAX_CHUNK_BYTES,
                    timeout: Optional[float] = None) -> str:
        """Uploads the mesh files (paths) and the optional initial-maps CSV (a path) in
        chunks of at most `chunk_bytes` (<= 1 MiB) and starts a build: the job id."""
        if not 0 < chunk_bytes <= MAX_CHUNK_BYTES:
            raise ValueError(f"chunk_bytes must be in [1, {MAX_CHUNK_BYTES}]")
        files = [(os.fspath(path), collections_pb2.FILE_KIND_MESH) for path in meshes]
        if initial_maps is not None:
            files.append((os.fspath(initial_maps), collections_pb2.FILE_KIND_INITIAL_MAPS))
        declared = [collections_pb2.UploadFile(name=os.path.basename(path), kind=kind,
                                               size=os.path.getsize(path))
                    for path, kind in files]
        header = collections_pb2.BuildHeader(
            collection=collection,
            options=collections_pb2.BuildOptions(samples=samples, metric=_METRICS[metric],
                                                 max_bases=max_bases,
                                                 skip_invalid=skip_invalid),
            files=declared)

        def messages():
            yield collections_pb2.BuildUpload(header=header)
            for index, ((path, _), entry) in enumerate(zip(files, declared)):
                with open(path, "rb") as stream:
                    offset = 0
                    while offset < entry.size:
                        data = stream.read(min(chunk_bytes, entry.size - offset))
                        if not data:
                            break  # the file shrank: the server refuses the sizes
                        yield collections_pb2.BuildUpload(chunk=collections_pb2.FileChunk(
                            file=index, offset=offset, data=data))
                        offset += len(data)

        job = self._unary("Collections.BuildCollection", self._collections.BuildCollection,
                          messages(), timeout)
        return job.job_id

    def watch_build(self, job_id: str, timeout: Optional[float] = None) -> Iterator:
        """The job's BuildEvent messages, up to and including its final one."""
        return self._stream("Collections.WatchBuild", self._collections.WatchBuild,
                            collections_pb2.WatchBuildRequest(job_id=job_id), timeout)

    def build(self, collection: str, meshes: Iterable, initial_maps=None, *,
              progress: Optional[Callable] = None, timeout: Optional[float] = None,
              **options) -> BuildResult:
        """start_build, then watch_build to the end; progress(event) gets every BuildEvent.
        A failed or cancelled job raises CmapsError with the job's error code."""
        job_id = self.start_build(collection, meshes, initial_maps, timeout=timeout, **options)
        events = 0
        for event in self.watch_build(job_id, timeout):
            events += 1
            if progress is not None:
                progress(event)
            if event.state not in _FINAL_JOB_STATES:
                continue
            if event.state != collections_pb2.JOB_STATE_SUCCEEDED:
                state = collections_pb2.JobState.Name(event.state)
                raise CmapsError("Collections.WatchBuild", _status_code(event.error.code),
                                 f"job {job_id} {state}: {event.error.message}")
            return BuildResult(job_id=job_id, collection=collection, version=event.version,
                               summary=json.loads(event.summary_json or "{}"),
                               events=events, elapsed_seconds=event.elapsed_seconds)
        raise InconsistentResponseError("Collections.WatchBuild",
                                        f"job {job_id}: the stream ended without a final state")

    def cancel_build(self, job_id: str) -> str:
        job = self._unary("Collections.CancelBuild", self._collections.CancelBuild,
                          collections_pb2.CancelBuildRequest(job_id=job_id))
        return collections_pb2.JobState.Name(job.state)

    def list_collections(self):
        return list(self._unary("Collections.ListCollections",
                                self._collections.ListCollections,
                                collections_pb2.ListCollectionsRequest()).collections)

    def get_collection(self, collection: str, version: int = 0):
        """The CollectionInfo message: versions, shapes (in order), sigma, ..."""
        return self._unary("Collections.GetCollection", self._collections.GetCollection,
                           collections_pb2.GetCollectionRequest(
                               ref=self._ref(collection, version)))

    def delete_collection(self, collection: str, version: int = 0) -> List[int]:
        response = self._unary("Collections.DeleteCollection",
                               self._collections.DeleteCollection,
                               collections_pb2.DeleteCollectionRequest(
                                   ref=self._ref(collection, version)))
        return list(response.deleted_versions)

    # ---- maps --------------------------------------------------------------------------

    def get_map(self, collection: str, source: str, target: str, level="samples", *,
                version: int = 0, timeout: Optional[float] = None) -> Map:
        """phi_ij (GetMap), reassembled from its chunks. level: samples or vertices."""
        request = maps_pb2.GetMapRequest(ref=self._ref(collection, version), source=source,
                                         target=target, level=_level(level))
        maps = list(assemble_maps("Maps.GetMap",
                                   self._stream("Maps.GetMap", self._maps.GetMap, request,
                                                timeout)))
        if len(maps) != 1:
            raise InconsistentResponseError("Maps.GetMap", f"{len(maps)} maps for one pair")
        return maps[0]

    def get_maps(self, collection: str, pairs: Optional[Iterable[Tuple[str, str]]] = None,
                 level="samples", *, version: int = 0,
                 timeout: Optional[float] = None) -> Dict[Tuple[str, str], Map]:
        """Many maps of one version (GetMaps); pairs None: every ordered pair i != j."""
        request = maps_pb2.GetMapsRequest(
            ref=self._ref(collection, version), level=_level(level),
            pairs=[common_pb2.ShapePair(source=s, target=t) for s, t in (pairs or ())])
        stream = self._stream("Maps.GetMaps", self._maps.GetMaps, request, timeout)
        return {(m.source, m.target): m for m in assemble_maps("Maps.GetMaps", stream)}

    def lookup(self, collection: str, source: str, target: str, vertices: Iterable[int], *,
               with_route: bool = False, version: int = 0,
               timeout: Optional[float] = None):
        """LookupPoints: a LookupPointsResponse (version, images in the order asked)."""
        return self._unary("Maps.LookupPoints", self._maps.LookupPoints,
                           maps_pb2.LookupPointsRequest(
                               ref=self._ref(collection, version), source=source,
                               target=target, vertices=list(vertices),
                               with_route=with_route), timeout)

    def stream_lookup(self, collection: str,
                      queries: Iterable[Tuple[str, str, Iterable[int]]], *,
                      with_route: bool = False, version: int = 0,
                      timeout: Optional[float] = None) -> Iterator[StreamLookupAnswer]:
        """StreamLookup: one answer per (source, target, vertices) query, in order; a bad
        query gets an answer with `error` set and the stream goes on. Request ids are
        0, 1, 2, ... in query order."""

        def requests():
            for request_id, (source, target, vertices) in enumerate(queries):
                yield maps_pb2.LookupPointsRequest(
                    ref=self._ref(collection, version), source=source, target=target,
                    vertices=list(vertices), with_route=with_route, request_id=request_id)

        expected = 0
        for answer in self._stream("Maps.StreamLookup", self._maps.StreamLookup, requests(),
                                   timeout):
            if answer.request_id != expected:
                raise InconsistentResponseError(
                    "Maps.StreamLookup",
                    f"answer for request {answer.request_id}, expected {expected}")
            expected += 1
            if answer.WhichOneof("result") == "status" and answer.status.code != 0:
                yield StreamLookupAnswer(answer.request_id, answer.version, None, CmapsError(
                    "Maps.StreamLookup", _status_code(answer.status.code),
                    answer.status.message))
            else:
                yield StreamLookupAnswer(answer.request_id, answer.version, answer.response,
                                         None)

    def cycle_stats(self, collection: str, *, version: int = 0,
                    timeout: Optional[float] = None):
        """GetCycleStats: the CycleStats message (Table 1 columns, units of sigma)."""
        return self._unary("Maps.GetCycleStats", self._maps.GetCycleStats,
                           maps_pb2.GetCycleStatsRequest(ref=self._ref(collection, version)),
                           timeout)

    def cycle_errors(self, collection: str, shape: str, *, max_cycles: int = 0,
                     version: int = 0, timeout: Optional[float] = None) -> list:
        """StreamCycleErrors: every CycleError of the cycles starting at `shape`."""
        request = maps_pb2.StreamCycleErrorsRequest(ref=self._ref(collection, version),
                                                    shape=shape, max_cycles=max_cycles)
        cycles, version_seen = [], None
        for chunk in self._stream("Maps.StreamCycleErrors", self._maps.StreamCycleErrors,
                                  request, timeout):
            if version_seen is not None and chunk.version != version_seen:
                raise InconsistentResponseError(
                    "Maps.StreamCycleErrors",
                    f"a chunk of version {chunk.version} in a stream of version {version_seen}")
            version_seen = chunk.version
            cycles.extend(chunk.cycles)
        return cycles

    # ---- transfer ----------------------------------------------------------------------

    def transfer(self, collection: str, source: str, target: str,
                 channels: Sequence[AttributeChannel], *, version: int = 0,
                 timeout: Optional[float] = None) -> TransferResult:
        """TransferAttributes: the channels of `source`, moved onto `target` through the
        dense map target -> source (target vertex v takes source vertex phi_ji(v)'s
        values)."""
        prepared = []  # (proto channel, is_label, flat values, components)
        for channel in channels:
            if channel.kind not in _ATTRIBUTE_KINDS:
                raise ValueError(f"channel {channel.name!r}: kind must be one of "
                                 f"{sorted(_ATTRIBUTE_KINDS)}, got {channel.kind!r}")
            kind, default = _ATTRIBUTE_KINDS[channel.kind]
            values = list(channel.values)
            nested = bool(values) and isinstance(values[0], (list, tuple))
            components = channel.components or (len(values[0]) if nested else default) or 1
            flat = [x for row in values for x in row] if nested else values
            is_label = kind == transfer_pb2.ATTRIBUTE_KIND_LABEL
            flat = [int(x) for x in flat] if is_label else [float(x) for x in flat]
            prepared.append((transfer_pb2.AttributeChannel(name=channel.name, kind=kind,
                                                           components=components),
                             is_label, flat, components))

        def requests():
            yield transfer_pb2.TransferRequest(header=transfer_pb2.TransferHeader(
                ref=self._ref(collection, version), source=source, target=target,
                channels=[p[0] for p in prepared]))
            for index, (_, is_label, flat, components) in enumerate(prepared):
                step = max(1, _TRANSFER_CHUNK_VALUES // components) * components
                for start in range(0, len(flat), step):
                    chunk = transfer_pb2.AttributeChunk(channel=index,
                                                        first_vertex=start // components)
                    if is_label:
                        chunk.labels.extend(flat[start:start + step])
                    else:
                        chunk.values.extend(flat[start:start + step])
                    yield transfer_pb2.TransferRequest(chunk=chunk)

        rpc = "Transfer.TransferAttributes"
        out = [[] for _ in prepared]
        version_seen, target_vertices, finished = None, None, False
        for message in self._stream(rpc, self._transfer.TransferAttributes, requests(),
                                    timeout):
            if finished:
                raise InconsistentResponseError(rpc, "a message after the last one")
            if version_seen is None:
                version_seen, target_vertices = message.version, message.target_vertices
            elif message.version != version_seen:
                raise InconsistentResponseError(
                    rpc, f"a message of version {message.version} in a stream of version "
                    f"{version_seen}")
            if message.HasField("chunk"):
                chunk = message.chunk
                if chunk.channel >= len(prepared):
                    raise InconsistentResponseError(rpc, f"values of channel {chunk.channel}")
                _, is_label, _, components = prepared[chunk.channel]
                values = out[chunk.channel]
                if chunk.first_vertex * components != len(values):
                    raise InconsistentResponseError(
                        rpc, f"channel {chunk.channel}: values from vertex "
                        f"{chunk.first_vertex}, expected {len(values) // components}")
                values.extend(chunk.labels if is_label else chunk.values)
            finished = message.last
        if not finished:
            raise InconsistentResponseError(rpc, "the stream ended without its last message")
        for (channel, _, _, components), values in zip(prepared, out):
            if len(values) != target_vertices * components:
                raise InconsistentResponseError(
                    rpc, f"channel {channel.name}: {len(values)} values for "
                    f"{target_vertices} target vertices x {components}")
        return TransferResult(
            version=version_seen, target_vertices=target_vertices,
            components={p[0].name: p[3] for p in prepared},
            values={p[0].name: values for p, values in zip(prepared, out)})
