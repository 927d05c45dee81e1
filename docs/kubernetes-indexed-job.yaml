# A render split across a Kubernetes cluster: an Indexed Job runs one pod per shard, each with
# its index in JOB_COMPLETION_INDEX (0 to completions − 1; rt-render counts shards from 1), and
# writes its part to a shared volume. When the Job is complete, one more command merges them:
#
#   kubectl apply -f docs/kubernetes-indexed-job.yaml
#   kubectl wait --for=condition=complete job/rt-render-shards --timeout=1h
#   rt-render merge /renders/big/part-*.bin -o /renders/big.png     (in a pod with the volume)
#
# The image is any with Node 20 and rt-render installed (npm install PATH/rt-studio-0.1.0.tgz);
# the scene and its textures come from the same volume. --workers matches the pod's CPU request
# (one thread per core of the node would oversubscribe it). Every pod must run the same build:
# `merge` refuses parts of another renderer version, scene or size, naming the part.
apiVersion: batch/v1
kind: Job
metadata:
  name: rt-render-shards
spec:
  completionMode: Indexed
  completions: 8          # the N of --shard I/N
  parallelism: 8          # pods at once; fewer is fine, the shards then queue
  backoffLimitPerIndex: 2 # a failed shard is retried alone (Kubernetes 1.29+)
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: registry.example.com/rt-render:0.1.0
          command: ["sh", "-c"]
          args:
            - >-
              rt-render /renders/big/scene.rt --textures /renders/big/textures
              --shard "$((JOB_COMPLETION_INDEX + 1))/8" --workers 4
              -o "/renders/big/part-$((JOB_COMPLETION_INDEX + 1)).bin"
          resources:
            requests: { cpu: "4", memory: 2Gi }
          volumeMounts:
            - { name: renders, mountPath: /renders }
      volumes:
        - name: renders
          persistentVolumeClaim: { claimName: renders }
