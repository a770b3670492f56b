// grpc.health.v1.Health/Check as the kubelet's gRPC probe sends it (plaintext, no
// metadata), with the two tiny messages encoded by hand (field 1 of each):
//   HealthCheckRequest { string service = 1; }
//   HealthCheckResponse { ServingStatus status = 1; }
import { spawn } from "node:child_process";
import grpc from "@grpc/grpc-js";

const statusNames = ["UNKNOWN", "SERVING", "NOT_SERVING", "SERVICE_UNKNOWN"];

function encodeRequest(service) {
  const name = Buffer.from(service, "utf8");
  if (name.length === 0) return Buffer.alloc(0);
  if (name.length > 127) throw new Error("service name too long for this encoder");
  return Buffer.concat([Buffer.from([0x0a, name.length]), name]);
}

function decodeResponse(bytes) {
  if (bytes.length === 0) return "UNKNOWN"; // status 0 is not sent
  if (bytes.length !== 2 || bytes[0] !== 0x08) throw new Error(`unexpected response ${bytes.toString("hex")}`);
  return statusNames[bytes[1]] ?? `status ${bytes[1]}`;
}

// Resolves to "SERVING", "NOT_SERVING", ... or rejects with the gRPC error (NOT_FOUND
// for a service name that the server does not know).
// `options`: channel arguments, e.g. {"grpc.service_config": JSON text}.
export function healthCheck(address, service, options = {}) {
  const client = new grpc.Client(address, grpc.credentials.createInsecure(), options);
  return new Promise((resolve, reject) => {
    client.makeUnaryRequest(
      "/grpc.health.v1.Health/Check",
      encodeRequest,
      decodeResponse,
      service,
      new grpc.Metadata(),
      { deadline: Date.now() + 5000 },
      (error, status) => {
        client.close();
        if (error) reject(error);
        else resolve(status);
      },
    );
  });
}

// Starts cmaps-server with `args`; resolves once it printed its port.
export function startServer(binary, args) {
  return new Promise((resolve, reject) => {
    const child = spawn(binary, args, { stdio: ["ignore", "pipe", "pipe"] });
    let stdout = "";
    const server = { child, stderr: "", port: 0 };
    child.stderr.on("data", (d) => (server.stderr += d));
    const timer = setTimeout(() => {
      child.kill("SIGKILL");
      reject(new Error(`no port printed in 30 s; stderr: ${server.stderr}`));
    }, 30000);
    child.stdout.on("data", (d) => {
      stdout += d;
      const m = stdout.match(/^port (\d+)$/m);
      if (m && !server.port) {
        clearTimeout(timer);
        server.port = Number(m[1]);
        resolve(server);
      }
    });
    child.on("exit", (code) => {
      if (!server.port) {
        clearTimeout(timer);
        reject(new Error(`cmaps-server exited (${code}): ${server.stderr}`));
      }
    });
  });
}

// Polls until the health of `service` is `want` (bounded: 100 tries, 100 ms apart).
export async function waitForHealth(address, service, want) {
  let last;
  for (let k = 0; k < 100; k++) {
    try {
      last = await healthCheck(address, service);
      if (last === want) return last;
    } catch (e) {
      last = e.message;
    }
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error(`health of '${service}' stayed ${last}, not ${want}`);
}
