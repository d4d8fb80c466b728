# One shard of a fuzzynav batch per completion index of a Kubernetes Indexed Job
# (docs/batch.md, "Sharding"). Pod K runs shard K/8 and writes its files to a shared volume;
# a second Job merges them once this one has completed:
#
#   kubectl apply -f scripts/k8s/batch-indexed-job.yaml
#   kubectl wait --for=condition=complete --timeout=24h job/fuzzynav-batch
#   kubectl apply -f scripts/k8s/merge-job.yaml
#
# `completions` and the N of `--shard` must agree. A failed pod is retried with the same
# index and writes the same rows (backoffLimitPerIndex needs Kubernetes 1.29 or later; use
# backoffLimit on older clusters). The image needs only the fuzzynav
# binary and the scenarios (here /scenarios); no shell is used: Kubernetes itself expands
# $(JOB_COMPLETION_INDEX) in the arguments from the container's environment.
apiVersion: batch/v1
kind: Job
metadata:
  name: fuzzynav-batch
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: registry.example/fuzzynav:0.1.0
          command: ["fuzzynav"]
          args:
            - batch
            - /scenarios
            - --methods=proposed,baseline
            - --seeds=0..100
            - --sonar-noise=0.01
            - --start-jitter=0.1
            - --target-jitter=0.1
            - --obstacle-jitter=0.05
            - --threads=4
            - --no-progress
            - --shard=$(JOB_COMPLETION_INDEX)/8
            - --csv=/out/shards/batch-$(JOB_COMPLETION_INDEX).csv
            - --json=/out/shards/batch-$(JOB_COMPLETION_INDEX).jsonl
          env:
            # The control plane sets this variable itself in Indexed Jobs; declaring it from
            # the annotation makes the $(...) expansion above independent of that.
            - name: JOB_COMPLETION_INDEX
              valueFrom:
                fieldRef:
                  fieldPath: metadata.annotations['batch.kubernetes.io/job-completion-index']
          resources:
            requests:
              cpu: "4"
              memory: 1Gi
          volumeMounts:
            - name: out
              mountPath: /out
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: fuzzynav-out   # ReadWriteMany, shared by every pod
