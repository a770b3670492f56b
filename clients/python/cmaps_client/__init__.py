"""A Python client of the cmaps.v1 service (proto/cmaps/v1, served by cmaps-server).

    from cmaps_client import Client
    with Client("127.0.0.1:50051", token="...") as client:
        client.wait_serving(timeout=10)
        version = client.build("cats", ["cat0.off", "cat1.off"], samples=256).version
        rows = client.get_map("cats", "cat0", "cat1")

The stubs are generated at build time into build/python (see clients/python/README.md);
they are found through sys.path, $CMAPS_PYTHON_STUBS, or the repository's build/python.
"""

from cmaps_client.client import (
    AttributeChannel,
    BuildResult,
    Client,
    CmapsError,
    InconsistentResponseError,
    Map,
    TransferResult,
)

__all__ = [
    "AttributeChannel",
    "BuildResult",
    "Client",
    "CmapsError",
    "InconsistentResponseError",
    "Map",
    "TransferResult",
]
