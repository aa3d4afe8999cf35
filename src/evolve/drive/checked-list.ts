/** A set file's or worker message's list, checked by its schema; the error names the first bad field under `name`. */
import * as v from 'valibot';

export function checkedList<S extends v.GenericSchema>(schema: S, raw: unknown, name: string): v.InferOutput<S> {
  const r = v.safeParse(schema, raw);
  if (r.success) return r.output;
  const issue = r.issues[0];
  const at = v.getDotPath(issue);
  throw new Error(`${name}${at ? `.${at}` : ''}: ${issue.message}`);
}
