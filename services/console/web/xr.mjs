// WebXR immersive-vr: the renderer is switched to side-by-side stereo and each eye of the headset shows its half
// of the frame (the whole frame in both eyes until the first stereo frame arrives). The renderer draws both eyes
// with its own IPD and asymmetric frustums, turned by the headset's pose: the page sends the viewer pose of each
// XR frame (orientation, and position relative to where the session began; at most one per POSE_INTERVAL_MS),
// the renderer checks it and echoes the orientation it drew with in each frame's header. No reprojection: a
// head turn shows after the renderer's state-to-photon time.
const VS = `#version 300 es
in vec2 p; out vec2 uv; uniform vec4 u_rect;
void main() { uv = u_rect.xy + (p * 0.5 + 0.5) * u_rect.zw; uv.y = 1.0 - uv.y; gl_Position = vec4(p, 0.0, 1.0); }`;
const FS = `#version 300 es
precision mediump float; in vec2 uv; out vec4 o; uniform sampler2D t;
void main() { o = texture(t, uv); }`;

const POSE_INTERVAL_MS = 14;  // ~72 poses per second at most; the renderer refuses more than its configured rate

export async function xrSupported() {
  return !!(navigator.xr && await navigator.xr.isSessionSupported('immersive-vr').catch(() => false));
}

export async function startXr(stream, report) {
  const session = await navigator.xr.requestSession('immersive-vr');
  // The headset wants both eyes: ask the renderer for side-by-side stereo, and mono again when it ends.
  stream.send({ stereo: true });
  session.addEventListener('end', () => stream.send({ stereo: false, head: null }));
  const canvas = document.createElement('canvas');
  const gl = canvas.getContext('webgl2', { xrCompatible: true });
  await gl.makeXRCompatible?.();
  const layer = new XRWebGLLayer(session, gl);
  session.updateRenderState({ baseLayer: layer });
  const space = await session.requestReferenceSpace('local');
  const compile = (type, src) => { const s = gl.createShader(type); gl.shaderSource(s, src); gl.compileShader(s); return s; };
  const prog = gl.createProgram();
  gl.attachShader(prog, compile(gl.VERTEX_SHADER, VS));
  gl.attachShader(prog, compile(gl.FRAGMENT_SHADER, FS));
  gl.linkProgram(prog);
  const buf = gl.createBuffer();
  gl.bindBuffer(gl.ARRAY_BUFFER, buf);
  gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 1, -1, -1, 1, 1, 1]), gl.STATIC_DRAW);
  const tex = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, tex);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  let uploaded = null;
  const info = { frames: 0, views: 0, eyes: [], viewports: [], stereoSource: false, posesSent: 0, head: null, headEcho: null };
  let origin = null, lastPoseMs = -1e9;
  const sendPose = (pose) => {
    const now = performance.now();
    if (now - lastPoseMs < POSE_INTERVAL_MS) return;
    const o = pose.transform.orientation, p = pose.transform.position;
    if (!origin) origin = { x: p.x, y: p.y, z: p.z };
    const n = Math.hypot(o.x, o.y, o.z, o.w) || 1;
    const head = { orientation: [o.x / n, o.y / n, o.z / n, o.w / n], position: [p.x - origin.x, p.y - origin.y, p.z - origin.z] };
    stream.send({ head });
    lastPoseMs = now;
    info.posesSent++;
    info.head = head;
  };
  const onFrame = (time, frame) => {
    session.requestAnimationFrame(onFrame);
    const pose = frame.getViewerPose(space);
    if (!pose) return;
    sendPose(pose);
    gl.bindFramebuffer(gl.FRAMEBUFFER, layer.framebuffer);
    gl.clearColor(0, 0, 0, 1);
    gl.clear(gl.COLOR_BUFFER_BIT);
    if (stream.latest && stream.latest !== uploaded) {
      gl.bindTexture(gl.TEXTURE_2D, tex);
      gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, gl.RGBA, gl.UNSIGNED_BYTE, stream.latest);
      uploaded = stream.latest;
    }
    const stereo = !!stream.latestHeader?.stereo;
    gl.useProgram(prog);
    gl.bindBuffer(gl.ARRAY_BUFFER, buf);
    const loc = gl.getAttribLocation(prog, 'p');
    gl.enableVertexAttribArray(loc);
    gl.vertexAttribPointer(loc, 2, gl.FLOAT, false, 0, 0);
    const rect = gl.getUniformLocation(prog, 'u_rect');
    info.eyes = [];
    info.viewports = [];
    pose.views.forEach((view, i) => {
      const vp = layer.getViewport(view);
      gl.viewport(vp.x, vp.y, vp.width, vp.height);
      const right = view.eye === 'right' || (view.eye === 'none' && i === 1);
      // Texture v runs top-down after the flip in the shader; the left eye takes u in [0, 0.5).
      gl.uniform4f(rect, stereo ? (right ? 0.5 : 0.0) : 0.0, 0.0, stereo ? 0.5 : 1.0, 1.0);
      if (uploaded) gl.drawArrays(gl.TRIANGLE_STRIP, 0, 4);
      info.eyes.push({ eye: view.eye, x: view.transform.position.x, y: view.transform.position.y, z: view.transform.position.z });
      info.viewports.push({ x: vp.x, y: vp.y, width: vp.width, height: vp.height });
    });
    info.frames++;
    info.views = pose.views.length;
    info.stereoSource = stereo;
    info.headEcho = stream.latestHeader?.head ? { orientation: stream.latestHeader.headOrientation, frame: stream.latestHeader.frame } : null;
    report?.(info);
  };
  session.requestAnimationFrame(onFrame);
  return session;
}
