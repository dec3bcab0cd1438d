// Live mode's scheduling. Every camera change is a request with a new generation number. The
// preview of the newest request runs as soon as the preview workers are free; the full result
// runs once the camera has rested for `restMs`, and a camera change while it runs cancels it. A
// result is drawn only while its request is still the newest, and a preview never replaces the
// full result of the same request.
export class LiveScheduler {
  /**
   * `runPreview(request)` and `runFull(request)` resolve to a result (or reject); a rejection of
   * a request that is no longer the newest is expected (cancellation) and ignored.
   * `cancelFull()` stops the full computation in flight. `draw(stage, request, result)` shows a
   * result; `fail(stage, request, error)` reports a failure of the newest request.
   * With `live` false only `fullNow` computes anything (the Reduce button).
   */
  constructor({ runPreview, runFull, cancelFull, draw, fail, restMs = 150, live = true }) {
    Object.assign(this, { runPreview, runFull, cancelFull, draw, fail, restMs, live });
    this.generation = 0;
    this.request = null;
    this.previewBusy = false;
    this.previewWanted = false;
    this.fullFor = null; // the request whose full result is being computed
    this.shown = { generation: -1, stage: null };
    this.timer = null;
  }

  /** The camera (or an option) changed: `viewpoint` is the new viewpoint. */
  change(viewpoint) {
    this.request = { generation: ++this.generation, viewpoint, t0: performance.now() };
    if (this.fullFor && this.live) {
      this.fullFor = null;
      this.cancelFull();
    }
    if (!this.live) return;
    this.previewWanted = true;
    this.pumpPreview();
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this.fullNow(), this.restMs);
  }

  isNewest(request) { return this.request !== null && request.generation === this.request.generation; }

  async pumpPreview() {
    if (this.previewBusy || !this.previewWanted) return;
    this.previewWanted = false;
    const request = this.request;
    if (this.shown.generation === request.generation) return;
    this.previewBusy = true;
    try {
      const result = await this.runPreview(request);
      if (this.isNewest(request) && this.shown.generation !== request.generation) {
        this.shown = { generation: request.generation, stage: 'preview' };
        this.draw('preview', request, result);
      }
    } catch (e) {
      if (this.isNewest(request)) this.fail('preview', request, e);
    } finally {
      this.previewBusy = false;
    }
    this.pumpPreview();
  }

  /** Computes the full result of the newest request now (rest timer or the Reduce button). */
  async fullNow() {
    clearTimeout(this.timer);
    const request = this.request;
    if (!request || this.fullFor === request) return;
    if (this.shown.generation === request.generation && this.shown.stage === 'full') return;
    if (this.fullFor) this.cancelFull();
    this.fullFor = request;
    try {
      const result = await this.runFull(request);
      // Without live mode the button's result is shown even after the camera moved on.
      if (this.fullFor === request && (this.isNewest(request) || !this.live)) {
        this.shown = { generation: request.generation, stage: 'full' };
        this.draw('full', request, result);
      }
    } catch (e) {
      if (this.fullFor === request) this.fail('full', request, e);
    } finally {
      if (this.fullFor === request) this.fullFor = null;
    }
  }

  /** Forgets everything (a new cloud): results in flight are dropped. */
  reset() {
    clearTimeout(this.timer);
    if (this.fullFor) this.cancelFull();
    this.fullFor = null;
    this.request = null;
    this.previewWanted = false;
    this.shown = { generation: -1, stage: null };
  }
}
