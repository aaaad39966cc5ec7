"""A Python client idle for several keepalive periods keeps its connection
(issue 14, item 7). Python's gRPC answers the server's pings only while it
has a call in flight, so a server that pings idle connections drops it."""
import os
import sys
import time
import unittest

sys.path.insert(0, os.environ["SHUTTLE_PY_STUBS"])
import grpc  # noqa: E402
from shuttle.v1 import motion_pb2, motion_pb2_grpc  # noqa: E402

TARGET = os.environ["SHUTTLE_TARGET"]


class IdleClientTest(unittest.TestCase):
    def test_idle_client_survives_keepalive(self):
        stub = motion_pb2_grpc.MotionStub(grpc.insecure_channel(TARGET))
        stub.DescribeStage(motion_pb2.DescribeStageRequest(), timeout=5)
        for idle_s in (3.5, 5.5):  # past time_ms + timeout_ms of the config
            time.sleep(idle_s)
            try:
                stub.DescribeStage(motion_pb2.DescribeStageRequest(), timeout=5)
            except grpc.RpcError as error:
                self.fail(f"after {idle_s} s idle: {error.code()} {error.details()}")


if __name__ == "__main__":
    unittest.main()
