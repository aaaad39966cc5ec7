'use strict';
// The Node client's half of tests/integration/clients_agree.py: runs every
// case of the shared table (its `request`, as client.plan takes it) against
// SHUTTLE_TARGET and prints one JSON line per case: the recommendation's
// predicted rate and settings, or the gRPC status name it was refused with.
//
//   node clients_agree_node.js tests/cases/plan_cases.json

const fs = require('node:fs');
const path = require('node:path');
const { connect } = require(path.join(__dirname, '..', '..', 'client', 'node', 'shuttle.js'));

async function main() {
  const table = JSON.parse(fs.readFileSync(process.argv[2], 'utf8'));
  const client = connect(process.env.SHUTTLE_TARGET || '127.0.0.1:50051', { timeoutMs: 60000 });
  const results = [];
  for (const c of table.cases) {
    try {
      const plan = await client.plan({ ...c.request, omit_trajectory: true });
      const r = plan.recommendation;
      const s = r.vendor_settings;
      results.push({
        name: c.name,
        rate_hz: r.predicted_cycle_hz,
        settings: [Number(s.distance_counts), s.vel_limit_rpm, s.acc_limit_rpm_s, s.dwell_ms],
      });
    } catch (error) {
      results.push({ name: c.name, code: error.codeName || String(error) });
    }
  }
  client.close();
  process.stdout.write(JSON.stringify(results) + '\n');
}

main().catch((error) => {
  console.error(error);
  process.exit(1);
});
