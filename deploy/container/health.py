#!/usr/bin/python3
"""shuttle-health: calls grpc.health.v1.Health/Check; exit 0 when SERVING.

    shuttle-health [TARGET [SERVICE]]

TARGET: host:port; default $SHUTTLE_HEALTH_TARGET, else $SHUTTLE_LISTEN with
an any-address host (0.0.0.0, [::]) replaced by 127.0.0.1, else
127.0.0.1:50051. SERVICE: default "" (the whole server).
$SHUTTLE_HEALTH_CA: a PEM CA file to check a TLS server with (and
$SHUTTLE_HEALTH_SERVER_NAME to override the name checked); unset, the
container's $SHUTTLE_TLS_DIR/ca.crt (default /etc/shuttle/tls) when the server
certificate is there too.

No generated stubs: the request and the response are serialized by hand.
HealthCheckRequest {string service = 1}; HealthCheckResponse {enum status = 1}
with 0 UNKNOWN, 1 SERVING, 2 NOT_SERVING, 3 SERVICE_UNKNOWN.
Exit codes: 0 SERVING, 1 any other status, 2 the call failed.
"""

import os
import sys

import grpc

STATUS_NAMES = {0: "UNKNOWN", 1: "SERVING", 2: "NOT_SERVING", 3: "SERVICE_UNKNOWN"}


def default_target():
    target = os.environ.get("SHUTTLE_HEALTH_TARGET")
    if target:
        return target
    listen = os.environ.get("SHUTTLE_LISTEN", "127.0.0.1:50051")
    host, _, port = listen.rpartition(":")
    if host in ("", "0.0.0.0", "[::]", "::"):
        host = "127.0.0.1"
    return f"{host}:{port}"


def encode_request(service):
    data = service.encode()
    if not data:
        return b""
    length, varint = len(data), bytearray()
    while True:
        byte = length & 0x7F
        length >>= 7
        varint.append(byte | (0x80 if length else 0))
        if not length:
            break
    return b"\x0a" + bytes(varint) + data


def decode_status(response):
    # Field 1, wire type 0 (varint): tag byte 0x08. Absent means 0 (UNKNOWN).
    i = 0
    while i < len(response):
        tag = response[i]
        i += 1
        if tag == 0x08:
            value, shift = 0, 0
            while True:
                byte = response[i]
                i += 1
                value |= (byte & 0x7F) << shift
                shift += 7
                if not byte & 0x80:
                    return value
        return None  # a field this probe does not know
    return 0


def main(argv):
    target = argv[1] if len(argv) > 1 else default_target()
    service = argv[2] if len(argv) > 2 else ""
    ca_file = os.environ.get("SHUTTLE_HEALTH_CA")
    if ca_file is None:  # the container's own TLS directory, when it serves TLS
        tls_dir = os.environ.get("SHUTTLE_TLS_DIR", "/etc/shuttle/tls")
        if all(os.path.exists(os.path.join(tls_dir, f)) for f in ("tls.crt", "ca.crt")):
            ca_file = os.path.join(tls_dir, "ca.crt")
    if ca_file:
        with open(ca_file, "rb") as f:
            credentials = grpc.ssl_channel_credentials(root_certificates=f.read())
        options = []
        if os.environ.get("SHUTTLE_HEALTH_SERVER_NAME"):
            options.append(("grpc.ssl_target_name_override",
                            os.environ["SHUTTLE_HEALTH_SERVER_NAME"]))
        channel = grpc.secure_channel(target, credentials, options=options)
    else:
        channel = grpc.insecure_channel(target)
    try:
        check = channel.unary_unary("/grpc.health.v1.Health/Check")  # bytes in, bytes out
        response = check(encode_request(service), timeout=float(
            os.environ.get("SHUTTLE_HEALTH_TIMEOUT", "2")))
    except grpc.RpcError as error:
        print(f"shuttle-health: {target}: {error.code().name}: {error.details()}",
              file=sys.stderr)
        return 2
    finally:
        channel.close()
    status = decode_status(response)
    name = STATUS_NAMES.get(status, f"status {status}")
    print(f"shuttle-health: {target}: {name}")
    return 0 if status == 1 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
