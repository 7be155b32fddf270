import { describe, expect, it } from 'vitest';
import { NUMBER_LABELS } from './annotation-edit';
import { keyLabels, phaseOf } from './phases';

describe('the labels of the number keys', () => {
  it('take the trial’s own label of each phase (GraspDB14 reference), else the defaults', () => {
    const data = ['.rest', 'reach-overopen-closing', '.grasp', 'retract-opening', '.rest'];
    expect(keyLabels(data, NUMBER_LABELS)).toEqual(data);
    expect(keyLabels([], NUMBER_LABELS)).toEqual(NUMBER_LABELS);
    // The most used label of a phase wins; a phase the data lacks keeps the default.
    expect(keyLabels(['reach-a', 'reach-b', 'reach-b', '.rest'], NUMBER_LABELS)).toEqual(['.rest', 'reach-b', '.grasp', 'retraction', '.rest']);
    // Every key's label is of its key's phase.
    const got = keyLabels(['reach-x', 'hold', 'release-y', 'unlabelled'], NUMBER_LABELS);
    expect(got.map(phaseOf)).toEqual(NUMBER_LABELS.map(phaseOf));
  });
});
