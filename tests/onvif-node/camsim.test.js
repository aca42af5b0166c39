// A third-party ONVIF client (npm "onvif") drives `ptzcov camsim`: connect with credentials,
// list profiles, read status, make an absolute move and see the new position.
'use strict';

const { test } = require('node:test');
const assert = require('node:assert/strict');
const { spawn } = require('node:child_process');
const net = require('node:net');
const path = require('node:path');
const { Cam } = require('onvif');

const BIN = process.env.PTZCOV_BIN;
const SCENE = process.env.PTZCOV_SCENE || path.join(__dirname, '../../config/demo-scene.json');

function portFree(port) {
  return new Promise((resolve) => {
    const srv = net.createServer();
    srv.once('error', () => resolve(false));
    srv.listen(port, '127.0.0.1', () => srv.close(() => resolve(true)));
  });
}

async function freePortBase(count) {
  for (let attempt = 0; attempt < 100; ++attempt) {
    // Below the kernel's ephemeral range (32768..), where client connections take their ports.
    const base = 20000 + Math.floor(Math.random() * 12000);
    let ok = true;
    for (let i = 0; i < count && ok; ++i) ok = await portFree(base + i);
    if (ok) return base;
  }
  throw new Error('no free loopback port range');
}

function startCamsim(base) {
  return new Promise((resolve, reject) => {
    const child = spawn(BIN, ['camsim', SCENE, '--port-base', String(base), '--bind', '127.0.0.1'],
                        { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    let err = '';
    const timer = setTimeout(() => {
      child.kill('SIGKILL');
      reject(new Error('camsim did not get ready: ' + out + err));
    }, 10000);
    child.stdout.on('data', (d) => {
      out += d;
      if (out.includes('camsim: ready')) {
        clearTimeout(timer);
        resolve(child);
      }
    });
    child.stderr.on('data', (d) => { err += d; });
    child.on('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`camsim exited early (${code}): ${err}`));
    });
  });
}

function call(cam, method, ...args) {
  return new Promise((resolve, reject) => {
    cam[method](...args, (err, result) => (err ? reject(err) : resolve(result)));
  });
}

function sleep(ms) {
  return new Promise((resolve) => setTimeout(resolve, ms));
}

test('npm onvif connects to camsim, lists profiles, reads status and moves', async () => {
  assert.ok(BIN, 'PTZCOV_BIN must point at the ptzcov binary');
  const base = await freePortBase(3);
  const child = await startCamsim(base);
  const exited = new Promise((resolve) => child.on('exit', (code, signal) => resolve({ code, signal })));
  try {
    // cam2 runs its clock two minutes behind: the client must learn it to authenticate.
    const cam = new Cam({
      hostname: '127.0.0.1', port: base + 1, path: '/onvif/device_service',
      username: 'admin', password: 'ptzcov-demo', timeout: 5000, autoconnect: false,
    });
    await new Promise((resolve, reject) => cam.connect((err) => (err ? reject(err) : resolve())));

    const info = await call(cam, 'getDeviceInformation');
    assert.equal(info.serialNumber, 'CAMSIM-0002');

    const profiles = await call(cam, 'getProfiles');
    assert.equal(profiles.length, 1);
    assert.equal(profiles[0].$.token, 'Profile_1');
    assert.ok(profiles[0].PTZConfiguration, 'the profile carries a PTZ configuration');
    assert.equal(cam.activeSource.profileToken, 'Profile_1');

    const nodes = await call(cam, 'getNodes');
    assert.ok(nodes.PTZNode_1, 'PTZ node listed');

    const before = await call(cam, 'getStatus', {});
    assert.equal(before.moveStatus.panTilt, 'IDLE');
    assert.equal(before.position.zoom, 0);

    const target = { x: 0.3, y: -0.4, zoom: 0.6 };
    await call(cam, 'absoluteMove', { ...target });
    let sawMoving = false;
    let now;
    const deadline = Date.now() + 10000;
    for (;;) {
      now = await call(cam, 'getStatus', {});
      if (now.moveStatus.panTilt === 'MOVING' || now.moveStatus.zoom === 'MOVING') sawMoving = true;
      if (now.moveStatus.panTilt === 'IDLE' && now.moveStatus.zoom === 'IDLE') break;
      assert.ok(Date.now() < deadline, 'move did not finish');
      await sleep(100);
    }
    assert.ok(sawMoving, 'status reported MOVING while the head travelled');
    assert.equal(now.position.x, target.x);
    assert.equal(now.position.y, target.y);
    assert.equal(now.position.zoom, target.zoom);

    await assert.rejects(call(cam, 'absoluteMove', { x: 2, y: 0, zoom: 0 }), /out of range/);
  } finally {
    child.kill('SIGTERM');
  }
  const { code } = await exited;
  assert.equal(code, 0, 'camsim exits cleanly on SIGTERM');
});
