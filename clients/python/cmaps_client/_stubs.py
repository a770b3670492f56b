"""Finds the Python stubs that the build generates from proto/ into build/python.

They are imported from sys.path when they are there; otherwise from $CMAPS_PYTHON_STUBS,
then from the build/python folder of the repository this package sits in.
"""

import importlib
import os
import sys

_MODULES = (
    "cmaps.v1.common_pb2",
    "cmaps.v1.collections_pb2",
    "cmaps.v1.collections_pb2_grpc",
    "cmaps.v1.maps_pb2",
    "cmaps.v1.maps_pb2_grpc",
    "cmaps.v1.transfer_pb2",
    "cmaps.v1.transfer_pb2_grpc",
    "grpc_health.v1.health_pb2",
    "grpc_health.v1.health_pb2_grpc",
)


def _candidates():
    from_env = os.environ.get("CMAPS_PYTHON_STUBS")
    if from_env:
        yield from_env
    # clients/python/cmaps_client/_stubs.py -> <repository>/build/python
    here = os.path.dirname(os.path.abspath(__file__))
    yield os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(here))), "build",
                       "python")


def _import_all():
    return [importlib.import_module(name) for name in _MODULES]


def load():
    try:
        return _import_all()
    except ImportError as first_error:
        for folder in _candidates():
            if os.path.isfile(os.path.join(folder, "cmaps", "v1", "maps_pb2.py")):
                if folder not in sys.path:
                    sys.path.insert(0, folder)
                importlib.invalidate_caches()
                return _import_all()
        raise ImportError(
            "cmaps_client: the generated stubs (cmaps.v1.*_pb2) are not importable; build "
            "the repository (bash setup.sh generates build/python) and put build/python "
            "on PYTHONPATH or in $CMAPS_PYTHON_STUBS") from first_error


(common_pb2, collections_pb2, collections_pb2_grpc, maps_pb2, maps_pb2_grpc, transfer_pb2,
 transfer_pb2_grpc, health_pb2, health_pb2_grpc) = load()
