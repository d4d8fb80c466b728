# Joins the shards written by scripts/k8s/batch-indexed-job.yaml into /out/batch.csv and
# /out/batch.jsonl. `merge` takes the shard files in any order and refuses a set that is
# incomplete or mixes batches, so the glob needs no sorting; a shell expands it here.
apiVersion: batch/v1
kind: Job
metadata:
  name: fuzzynav-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example/fuzzynav:0.1.0
          command: ["/bin/sh", "-c"]
          args:
            - >-
              fuzzynav merge /out/shards/batch-*.csv -o /out/batch.csv &&
              fuzzynav merge /out/shards/batch-*.jsonl -o /out/batch.jsonl
          volumeMounts:
            - name: out
              mountPath: /out
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: fuzzynav-out
